#include "multimorph/core/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>

#include "multimorph/core/errors.h"
#include "multimorph/core/topology.h"
#include "multimorph/core/weld.h"

namespace mm {
namespace {

std::string plural(int n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

// Corner of face f whose vertex is v (-1 if none).
int corner_of(const TriMesh& mesh, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (mesh.triangles[f][k] == v) return 3 * f + k;
  return -1;
}

// Vertices whose incident corners split into more than one fan across two-face edges.
int count_nonmanifold_vertices(const TriMesh& mesh, const MeshTopology& topo) {
  DisjointSets fans(3 * mesh.num_faces());
  for (size_t h = 0; h < topo.twin.size(); ++h) {
    const int t = topo.twin[h];
    if (t < 0 || t < static_cast<int>(h)) continue;
    const int f = static_cast<int>(h) / 3;
    const int g = t / 3;
    for (int v : {mesh.triangles[f][h % 3], mesh.triangles[f][(h + 1) % 3]}) {
      const int cg = corner_of(mesh, g, v);
      if (cg >= 0) fans.unite(corner_of(mesh, f, v), cg);
    }
  }
  int count = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const int begin = topo.vertex_face_offsets[v];
    const int end = topo.vertex_face_offsets[v + 1];
    for (int i = begin + 1; i < end; ++i) {
      if (fans.find(topo.vertex_faces[i]) != fans.find(topo.vertex_faces[begin])) {
        ++count;
        break;
      }
    }
  }
  return count;
}

// Tries to orient every component consistently by a breadth-first walk over two-face edges.
// flip[f] says which faces to reverse; returns false when some component is non-orientable.
bool consistent_orientation(const TriMesh& mesh, const MeshTopology& topo, std::vector<char>& flip) {
  const int nf = mesh.num_faces();
  flip.assign(nf, 0);
  std::vector<char> seen(nf, 0);
  bool orientable = true;
  std::queue<int> queue;
  for (int seed = 0; seed < nf; ++seed) {
    if (seen[seed]) continue;
    seen[seed] = 1;
    queue.push(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int t = topo.twin[3 * f + k];
        if (t < 0) continue;
        const int g = t / 3;
        // Consistent when the twin runs the other way: a->b in f, b->a in g.
        const bool same_direction = mesh.triangles[f][k] == mesh.triangles[g][t % 3];
        const char want = static_cast<char>(flip[f] ^ same_direction);
        if (!seen[g]) {
          seen[g] = 1;
          flip[g] = want;
          queue.push(g);
        } else if (flip[g] != want) {
          orientable = false;
        }
      }
    }
  }
  return orientable;
}

bool is_degenerate(const TriMesh& mesh, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3& a = mesh.positions[t[0]];
  const Vec3& b = mesh.positions[t[1]];
  const Vec3& c = mesh.positions[t[2]];
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !((b - a).cross(c - a).norm() > 1e-12 * longest);  // also true for NaN
}

}  // namespace

MeshReport analyze(const TriMesh& mesh) {
  MeshReport r;
  r.num_vertices = mesh.num_vertices();
  r.num_faces = mesh.num_faces();
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) ++r.nonfinite_vertices;
  r.box = bounding_box(mesh);

  // Faces with out-of-range indices make every other question moot.
  for (const Tri& t : mesh.triangles)
    for (int v : t)
      if (v < 0 || v >= r.num_vertices) {
        ++r.invalid_faces;
        break;
      }
  if (r.invalid_faces > 0) {
    r.genus = -1;
    return r;
  }

  const MeshTopology topo = build_topology(mesh);
  r.num_edges = static_cast<int>(topo.edges.size());
  for (int v = 0; v < r.num_vertices; ++v)
    if (topo.vertex_face_offsets[v + 1] == topo.vertex_face_offsets[v]) ++r.unused_vertices;

  std::vector<std::array<int, 3>> sorted_faces(mesh.triangles.begin(), mesh.triangles.end());
  for (auto& t : sorted_faces) std::sort(t.begin(), t.end());
  std::sort(sorted_faces.begin(), sorted_faces.end());
  r.duplicate_faces = static_cast<int>(sorted_faces.end() - std::unique(sorted_faces.begin(), sorted_faces.end()));
  for (const Tri& t : mesh.triangles)
    if (is_degenerate(mesh, t)) ++r.degenerate_faces;

  DisjointSets boundary(r.num_vertices);
  std::vector<char> on_boundary(r.num_vertices, 0);
  for (const Edge& e : topo.edges) {
    if (e.num_faces == 1) {
      ++r.boundary_edges;
      boundary.unite(e.v0, e.v1);
      on_boundary[e.v0] = on_boundary[e.v1] = 1;
    } else if (e.num_faces > 2) {
      ++r.nonmanifold_edges;
    }
  }
  for (int v = 0; v < r.num_vertices; ++v)
    if (on_boundary[v] && boundary.find(v) == v) ++r.boundary_loops;
  r.nonmanifold_vertices = count_nonmanifold_vertices(mesh, topo);

  for (size_t h = 0; h < topo.twin.size(); ++h) {
    const int t = topo.twin[h];
    if (t >= 0 && mesh.triangles[h / 3][h % 3] == mesh.triangles[t / 3][t % 3]) r.consistently_oriented = false;
  }
  std::vector<char> flip;
  r.orientable = consistent_orientation(mesh, topo, flip);

  std::vector<int> label;
  r.components = connected_components(mesh, label);
  r.euler_characteristic = (r.num_vertices - r.unused_vertices) - r.num_edges + r.num_faces;
  // chi = sum over components (2 - 2 g_i - b_i)
  if (r.manifold() && r.orientable) r.genus = (2 * r.components - r.boundary_loops - r.euler_characteristic) / 2;
  r.area = surface_area(mesh);
  r.volume = signed_volume(mesh);
  return r;
}

bool MeshReport::morphable() const { return blockers().empty(); }

std::vector<std::string> MeshReport::blockers() const {
  std::vector<std::string> why;
  if (num_faces == 0) {
    why.push_back(num_vertices == 0 ? "empty: no vertices and no faces" : "no faces (a point cloud)");
    return why;
  }
  if (invalid_faces > 0) {
    why.push_back(plural(invalid_faces, "face has a vertex index", "faces have vertex indices") + " out of range");
    return why;
  }
  if (nonfinite_vertices > 0)
    why.push_back(plural(nonfinite_vertices, "vertex has", "vertices have") + " NaN or infinite coordinates");
  if (nonmanifold_edges > 0)
    why.push_back(plural(nonmanifold_edges, "non-manifold edge", "non-manifold edges") + " (3 or more faces)");
  if (nonmanifold_vertices > 0)
    why.push_back(plural(nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices"));
  if (boundary_edges > 0)
    why.push_back("open: " + plural(boundary_loops, "boundary loop", "boundary loops") + " (" +
                  plural(boundary_edges, "boundary edge", "boundary edges") + ")");
  if (!orientable) why.push_back("non-orientable");
  if (components > 1) why.push_back(std::to_string(components) + " connected components: a spherical map needs one");
  if (why.empty() && genus != 0) why.push_back("genus " + std::to_string(genus) + ": a spherical map needs genus 0");
  return why;
}

std::vector<std::string> MeshReport::warnings() const {
  std::vector<std::string> notes;
  if (unused_vertices > 0) notes.push_back(plural(unused_vertices, "unused vertex", "unused vertices"));
  if (degenerate_faces > 0)
    notes.push_back(plural(degenerate_faces, "degenerate (zero-area) face", "degenerate (zero-area) faces"));
  if (duplicate_faces > 0) notes.push_back(plural(duplicate_faces, "duplicate face", "duplicate faces"));
  if (orientable && !consistently_oriented) notes.push_back("inconsistently oriented faces (fixable)");
  if (closed() && manifold() && orientable && consistently_oriented && volume < 0)
    notes.push_back("faces point inward (fixable)");
  return notes;
}

namespace {

// A triangle soup (one vertex per corner, common from exporters) is usable once welded: the
// advice, when welding coincident (or 1e-6-close) vertices would make `mesh` morphable.
std::string weld_advice(const TriMesh& mesh, const MeshReport& report) {
  if (report.closed() && report.manifold() && report.components == 1) return "";
  for (const double eps : {0.0, 1e-6}) {
    TriMesh welded = mesh;
    weld_vertices(welded, eps);
    orient_outward(welded);
    if (analyze(welded).morphable())
      return eps == 0 ? "; welding its coincident vertices makes it usable: --weld 0"
                      : "; welding vertices 1e-6 of the diagonal apart makes it usable: --weld 1e-6";
  }
  return "";
}

}  // namespace

void require_morphable(const TriMesh& mesh, const std::string& name) {
  const MeshReport report = analyze(mesh);
  const auto why = report.blockers();
  if (!why.empty()) throw TopologyError(name + ": " + why.front() + weld_advice(mesh, report));
}

bool orient_outward(TriMesh& mesh) {
  for (const Tri& t : mesh.triangles)
    for (int v : t)
      if (v < 0 || v >= mesh.num_vertices()) return false;
  const MeshTopology topo = build_topology(mesh);
  for (const Edge& e : topo.edges)
    if (e.num_faces > 2) return false;
  std::vector<char> flip;
  if (!consistent_orientation(mesh, topo, flip)) return false;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (flip[f]) std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);

  // Per closed component: outward means positive enclosed volume.
  std::vector<int> label;
  const int nc = connected_components(mesh, label);
  std::vector<double> volume(nc, 0.0);
  const Vec3 o = bounding_box(mesh).center();
  for (const Tri& t : mesh.triangles)
    volume[label[t[0]]] += (mesh.positions[t[0]] - o).dot((mesh.positions[t[1]] - o).cross(mesh.positions[t[2]] - o));
  for (Tri& t : mesh.triangles)
    if (volume[label[t[0]]] < 0) std::swap(t[1], t[2]);
  return true;
}

bool prepare_morph_input(TriMesh& mesh, const std::string& name) {
  const MeshReport check = analyze(mesh);
  const bool flip = check.morphable() && (!check.consistently_oriented || check.volume < 0);
  if (flip) orient_outward(mesh);
  require_morphable(mesh, name);
  return flip;
}

}  // namespace mm
