"""A probe robot for collision tests: six joints at one point (q = 0 leaves every link at the
base frame) and a single collision element on link6, so that the base placement puts a
known shape at a known pose."""

from __future__ import annotations

import weldcpp

_JOINT = """  <joint name="joint{i}" type="continuous">
    <parent link="{parent}"/><child link="link{i}"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit velocity="1" effort="1"/>
  </joint>
"""


def probe_urdf(geometry_xml: str, origin: str = '<origin xyz="0 0 0" rpy="0 0 0"/>', extra_links: str = "") -> str:
    links = ['  <link name="base_link"/>\n']
    for i in range(1, 6):
        links.append(f'  <link name="link{i}"/>\n')
    links.append(
        f'  <link name="link6"><collision>{origin}<geometry>{geometry_xml}</geometry></collision></link>\n'
        '  <link name="weld_tip"/>\n'
    )
    joints = [_JOINT.format(i=i, parent="base_link" if i == 1 else f"link{i - 1}") for i in range(1, 7)]
    tip = (
        '  <joint name="tip" type="fixed"><parent link="link6"/><child link="weld_tip"/>'
        '<origin xyz="0 0 0" rpy="0 0 0"/></joint>\n'
    )
    return '<?xml version="1.0"?>\n<robot name="probe">\n' + "".join(links + joints) + tip + extra_links + "</robot>\n"


def probe(geometry_xml: str, **kw) -> weldcpp.Robot:
    return weldcpp.Robot.from_urdf_string(probe_urdf(geometry_xml, **kw))
