// CAD mesh files -> TriangleMesh with assimp (design.md: assimp 5.2 and its pitfalls).
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "weldcpp/collision/collision.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}

bool has_extension(const std::string& path, const char* ext) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

// Appends the triangles of every mesh under `node`, in the file's root frame.
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent, TriangleMesh& out) {
  const Eigen::Matrix4d T = parent * to_eigen(node.mTransformation);
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      out.vertices.push_back((T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by SortByPType
      out.triangles.emplace_back(first + int(face.mIndices[0]), first + int(face.mIndices[1]),
                                 first + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, out);
}

// Every undirected edge used by exactly two triangles (vertices joined by assimp).
bool is_closed(const TriangleMesh& mesh) {
  std::vector<uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint64_t a = uint32_t(t[e]), b = uint32_t(t[(e + 1) % 3]);
      if (a == b) continue;
      edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(path + ": " + what); };
  if (!scale.allFinite() || (scale.array() <= 0.0).any()) fail("mesh scale must be positive and finite");
  require_regular_file(path, "mesh file");  // before opening: a FIFO would block (issue 16)
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail("cannot open mesh file (missing or unreadable)");
    if (probe.peek() == std::ifstream::traits_type::eof()) fail("the mesh file is empty");
  }
  Assimp::Importer importer;
  // design.md: STL repeats each vertex per triangle; drop normals and other per-vertex data
  // so that JoinIdenticalVertices joins by position alone.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                          aiComponent_CAMERAS | aiComponent_MATERIALS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    const std::string why = importer.GetErrorString();
    fail("cannot read the mesh (unsupported or corrupt file" + (why.empty() ? std::string() : ": " + why) + ")");
  }
  // Collada: assimp applies the file's <unit meter=> and turns its declared up axis into
  // assimp's +y (design.md); turn +y into the world's +z so that the file's up stays up.
  // Other formats declare no up axis: their coordinates are taken as they are.
  Eigen::Matrix4d root = Eigen::Matrix4d::Identity();
  if (has_extension(path, "dae")) root.block<3, 3>(0, 0) << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, root, mesh);
  if (mesh.triangles.empty()) fail("the file holds no triangles (empty mesh)");
  for (auto& v : mesh.vertices) {
    if (!v.allFinite()) fail("the mesh has a non-finite vertex");
    v = v.cwiseProduct(scale);
    // issue 16: checked after scaling too (scale 1e300 overflows FCL's arithmetic).
    if (!(v.cwiseAbs().maxCoeff() <= kMaxLength))
      fail("scale: the scaled mesh reaches beyond " + std::to_string(int(kMaxLength)) +
           " m (expected a scale that keeps coordinates within it)");
  }
  // issue 16: only degenerate triangles (collinear or repeated vertices) bound nothing, so
  // nothing could ever collide with the object.
  const auto& V = mesh.vertices;
  if (std::none_of(mesh.triangles.begin(), mesh.triangles.end(), [&](const Eigen::Vector3i& t) {
        return (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]).squaredNorm() > 0.0;
      }))
    fail("every triangle of the mesh has zero area (collinear or repeated vertices)");
  mesh.closed = is_closed(mesh);
  return mesh;
}

}  // namespace weldcpp
