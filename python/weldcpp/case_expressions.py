"""Case parameters and the arithmetic expressions that use them (spec: the uncertainty of a
case's reconstructed dimensions; docs/file_formats.md "Parameters and expressions").

A case file may declare named dimensions in a ``parameters:`` block, each with a nominal
value, a range and a one-line reason::

    parameters:
      rib_t_m: {nominal: 0.02, min: 0.01, max: 0.04, reason: "the rib's thickness is not in the paper"}

Any number in ``scene``, ``seams`` and ``bases`` may then be a string expression over them
(``"rib_t_m / 2"``, ``"-(0.49 + rib_t_m / 2)"``). The expressions are evaluated in the raw
YAML data, before the schema sees it, so everything downstream of the schema is
unchanged. A file without a ``parameters:`` block is read exactly as before (a string is
never a number there).

Safety (a case file is input from anywhere, issue 16): expressions are evaluated by
``simpleeval`` (never Python's ``eval``), with only numbers, the parameters, ``pi``, ``e``,
``+ - * / // % **``, unary signs and the functions in :data:`FUNCTIONS`: no attributes, no
strings, no comparisons, no subscripts, no keyword arguments. An expression is at most
:data:`MAX_EXPRESSION_CHARS` long, a power is done in floats (it overflows to an error
instead of building a huge integer), and every failure is one bounded line.

Exactness: numbers and parameter values are taken as the decimals written, ``+ - * /`` are
exact (fractions) and the result is rounded to a float once, so ``"0.00425 + 0.035"`` is
the very float ``0.03925`` is; a case's nominal geometry written as expressions is then the
geometry its plain numbers gave, to the last bit. Functions and powers work in floats.
"""

from __future__ import annotations

import ast
import keyword
import math
import operator
import re
from collections.abc import Mapping
from fractions import Fraction

import simpleeval

from .case_input import CaseError, short_repr
from .parameter import Parameter

MAX_EXPRESSION_CHARS = 400  # the bundled cases' longest is ~40; a formula, not a program
MAX_PARAMETERS = 100  # a case with more is a different tool's job
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")
# The sections whose numbers may be expressions (spec: "used by the scene, the seams and
# the bases"), and the keys there whose values are names or text, never numbers.
SECTIONS = ("scene", "seams", "bases")
TEXT_KEYS = frozenset({"kind", "path", "mounted_on", "surfaces", "along"})

CONSTANTS = {"pi": math.pi, "e": math.e}
FUNCTIONS = {f.__name__: f for f in (math.sqrt, math.sin, math.cos, math.tan, math.asin, math.acos, math.atan,
                                     math.atan2, math.radians, math.degrees, math.hypot)}
FUNCTIONS.update(abs=abs, min=min, max=max)


def _number(x) -> Fraction:
    """Every operand is an exact decimal (the float's shortest repr, as written in the file):
    no strings ('a' * 10**9), no bools."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"expected a number, got {type(x).__name__}")
    if isinstance(x, float) and not math.isfinite(x):
        raise OverflowError("not a finite number")
    return Fraction(x) if isinstance(x, int) else Fraction(repr(x))


def _binary(f):
    return lambda a, b: f(_number(a), _number(b))


def _power(a, b):
    # In floats: math.pow raises OverflowError instead of returning inf, and never builds
    # a huge integer or fraction (9**9**9).
    return math.pow(_number(a), _number(b))


_OPERATORS = {ast.Add: _binary(operator.add), ast.Sub: _binary(operator.sub), ast.Mult: _binary(operator.mul),
              ast.Div: _binary(operator.truediv), ast.FloorDiv: _binary(operator.floordiv),
              ast.Mod: _binary(operator.mod), ast.Pow: _power,
              ast.USub: lambda a: -_number(a), ast.UAdd: lambda a: _number(a)}


def _evaluator(values: Mapping[str, float]) -> simpleeval.SimpleEval:
    names = {n: _number(v) for n, v in {**CONSTANTS, **values}.items()}
    ev = simpleeval.SimpleEval(operators=_OPERATORS, functions=FUNCTIONS, names=names)

    def constant(node):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise TypeError(f"only numbers may appear, not {short_repr(node.value)}")
        return _number(node.value)

    # Only arithmetic: every other node type (attributes, subscripts, comparisons, strings,
    # conditionals, keyword arguments, f-strings) is FeatureNotAvailable.
    ev.nodes = {ast.Expression: lambda node: ev._eval(node.body), ast.Name: ev.nodes[ast.Name],
                ast.UnaryOp: ev.nodes[ast.UnaryOp], ast.BinOp: ev.nodes[ast.BinOp], ast.Call: ev.nodes[ast.Call],
                ast.Constant: constant}
    return ev


def evaluate(text: str, values: Mapping[str, float]) -> float:
    """The value of expression ``text`` over ``values``; raises ValueError with a short
    reason (the caller adds the file and the field)."""
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ValueError(f"expression of {len(text)} characters (at most {MAX_EXPRESSION_CHARS})")
    ev = _evaluator(values)
    try:
        tree = ast.parse(text.strip(), mode="eval")  # one expression; a statement is a SyntaxError
        result = float(_number(ev.eval(text, previously_parsed=tree)))  # rounded once, at the end
    except simpleeval.NameNotDefined as e:
        known = ", ".join(values) or "none declared"
        raise ValueError(f"unknown name {e.name!r} (parameters: {known}; constants: pi, e)") from None
    except simpleeval.FunctionNotDefined as e:
        raise ValueError(f"unknown function {short_repr(e.func_name)} (functions: {', '.join(FUNCTIONS)})") from None
    except SyntaxError as e:
        raise ValueError(f"not an expression ({e.msg})") from None
    except ZeroDivisionError:
        raise ValueError("refused (division by zero)") from None
    except OverflowError:
        raise ValueError("refused (a number too large for a float)") from None
    except Exception as e:  # noqa: BLE001 - simpleeval and math raise many types (FeatureNotAvailable, domain)
        message = str(e).split("\n")[0][:120] or type(e).__name__
        raise ValueError(f"refused ({type(e).__name__}: {message})") from None
    return result


def values_of(file, parameters: Mapping[str, Parameter], overrides: Mapping | None) -> dict:
    """name -> value: the nominals, with ``overrides`` checked against the names and ranges."""
    values = {n: p.nominal for n, p in parameters.items()}
    for name, value in (overrides or {}).items():
        if name not in parameters:
            known = ", ".join(parameters) or "the case declares none"
            raise CaseError(f"{file}: no parameter {short_repr(name)} (parameters: {known})")
        p = parameters[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise CaseError(f"{file}: parameters.{name}: expected a finite number, got {short_repr(value)}")
        if not p.low <= value <= p.high:
            raise CaseError(f"{file}: parameters.{name} = {value:g} is outside its range [{p.low:g}, {p.high:g}]")
        values[name] = float(value)
    return values


def substitute(file, data: dict, values: Mapping[str, float]) -> dict:
    """``data`` with every string at a number's place in SECTIONS replaced by its value.

    A new tree is built; a node shared through YAML anchors is rebuilt once and stays shared
    (an alias bomb stays small), and a node that contains itself stays a loop for the schema
    to refuse. Errors name the file and the field: ``scene.rib.size_m[0]``."""
    memo: dict = {}

    def walk(node, where: str, text_ok: bool):
        if isinstance(node, str):
            if text_ok:
                return node
            try:
                return evaluate(node, values)
            except ValueError as e:
                raise CaseError(f"{file}: {where}: {short_repr(node)}: {e}") from None
        if not isinstance(node, (dict, list)):
            return node
        if id(node) in memo:
            return memo[id(node)]
        if isinstance(node, list):
            out: list = []
            memo[id(node)] = out
            out.extend(walk(v, f"{where}[{i}]", text_ok) for i, v in enumerate(node))
            return out
        out_d: dict = {}
        memo[id(node)] = out_d
        for k, v in node.items():
            out_d[k] = walk(v, f"{where}.{k}", text_ok or k in TEXT_KEYS)
        return out_d

    out = dict(data)
    for section in SECTIONS:
        if isinstance(data.get(section), dict):
            # The names of objects, bases and seams are keys: their values are walked.
            out[section] = {k: walk(v, f"{section}.{k}", False) for k, v in data[section].items()}
    return out


def reserved(name: str) -> str | None:
    """Why ``name`` cannot be a parameter's name, or None."""
    if not NAME.match(name):
        return "expected an identifier (letters, digits, _; not starting with a digit; at most 64)"
    if keyword.iskeyword(name) or name in CONSTANTS or name in FUNCTIONS:
        return "a Python keyword, constant or function of the expressions"
    return None
