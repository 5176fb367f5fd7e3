#include "multimorph/shapes/shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "multimorph/core/errors.h"
#include "multimorph/shapes/generators.h"

namespace mm {

namespace {


int segments_for(double length, double edge) { return std::max(1, static_cast<int>(std::lround(length / edge))); }

// Convex polyhedra: a face is turned so that its normal points away from the origin.
bool faces_out(const std::vector<Vec3>& c, int a, int b, int d) {
  return (c[b] - c[a]).cross(c[d] - c[a]).dot(c[a] + c[b] + c[d]) > 0.0;
}

void add_outward_triangle(PolyhedronBuilder& builder, const std::vector<Vec3>& c, int a, int b, int d, int f) {
  if (faces_out(c, a, b, d)) builder.add_triangle(a, b, d, f);
  else builder.add_triangle(a, d, b, f);
}

// ---- Subdivided polyhedra -------------------------------------------------------------------

TriMesh sphere(double edge) {
  // Geodesic sphere of radius 1/2: an icosahedron, faces cut into f^2 triangles, projected.
  const double phi = std::numbers::phi;
  std::vector<Vec3> c;
  for (double s : {-1.0, 1.0})
    for (double t : {-1.0, 1.0}) {
      c.emplace_back(0.0, s, t * phi);
      c.emplace_back(s, t * phi, 0.0);
      c.emplace_back(t * phi, 0.0, s);
    }
  const double arc = 0.5 * std::atan(2.0);  // angle between neighbouring corners, radius 1/2
  const int f = segments_for(arc, edge);
  PolyhedronBuilder builder(c);
  const int n = static_cast<int>(c.size());
  const auto adjacent = [&](int i, int j) { return std::abs((c[i] - c[j]).norm() - 2.0) < 1e-9; };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) add_outward_triangle(builder, c, i, j, k, f);
  TriMesh mesh = builder.take();
  for (Vec3& p : mesh.positions) p = 0.5 * p.normalized();
  return mesh;
}

TriMesh decahedron(double edge) {
  // Pentagonal bipyramid with equilateral faces (Johnson solid J13), apexes on the y axis.
  const double e = 0.62;
  const double rp = e / (2.0 * std::sin(std::numbers::pi / 5.0));
  const double hp = std::sqrt(e * e - rp * rp);
  std::vector<Vec3> c = {Vec3(0.0, hp, 0.0), Vec3(0.0, -hp, 0.0)};
  for (int k = 0; k < 5; ++k) c.emplace_back(rp * std::sin(2 * std::numbers::pi * k / 5), 0.0, rp * std::cos(2 * std::numbers::pi * k / 5));
  PolyhedronBuilder builder(c);
  const int f = segments_for(e, edge);
  for (int apex : {0, 1})
    for (int k = 0; k < 5; ++k) add_outward_triangle(builder, c, apex, 2 + k, 2 + (k + 1) % 5, f);
  return builder.take();
}

TriMesh prism(double edge) {
  // Triangular prism along x: equilateral cross-section of side 0.8, length 1.
  const double side = 0.8;
  const double length = 1.0;
  const double rho = side / std::sqrt(3.0);
  std::vector<Vec3> c;
  for (double x : {-0.5 * length, 0.5 * length})
    for (double deg : {90.0, 210.0, 330.0}) {
      const double t = deg * std::numbers::pi / 180.0;
      c.emplace_back(x, rho * std::sin(t), rho * std::cos(t));
    }
  PolyhedronBuilder builder(c);
  const int f = segments_for(side, edge);
  const int nl = segments_for(length, edge);
  add_outward_triangle(builder, c, 0, 1, 2, f);
  add_outward_triangle(builder, c, 3, 4, 5, f);
  for (int k = 0; k < 3; ++k) {
    const int a = k;
    const int b = (k + 1) % 3;
    if (faces_out(c, a, b, 3 + a)) builder.add_quad(a, b, 3 + b, 3 + a, f, nl);
    else builder.add_quad(a, 3 + a, 3 + b, b, nl, f);
  }
  return builder.take();
}

// ---- Boxes ----------------------------------------------------------------------------------

TriMesh cube(int resolution) {
  return box_union({{Vec3::Constant(-0.5), Vec3::Constant(0.5)}}, 1.0 / resolution);
}

TriMesh hammer(double edge) {
  // A head across the top of a handle; the handle's end lies strictly inside the head's bottom.
  const Box head{Vec3(-0.35, 0.3, -0.08), Vec3(0.35, 0.5, 0.08)};
  const Box handle{Vec3(-0.045, -0.5, -0.035), Vec3(0.045, 0.3, 0.035)};
  return box_union({head, handle}, edge);
}

// ---- Surfaces of revolution (profiles in (r, y), bottom pole first) -------------------------

TriMesh cylinder(double edge) {
  Profile p(Vec2(0.0, -0.5));
  p.line_to({0.5, -0.5}).line_to({0.5, 0.5}).line_to({0.0, 0.5});
  return revolve(p, edge);
}

TriMesh cone(double edge) {
  Profile p(Vec2(0.0, -0.5));
  p.line_to({0.5, -0.5}).line_to({0.0, 0.5});
  return revolve(p, edge);
}

TriMesh capsule(double edge) {
  // Radius 1/4, straight part 1/2: height 1.
  const double r = 0.25;
  Profile p(Vec2(0.0, -0.5));
  p.arc_to({0.0, -0.25}, 0.0).line_to({r, 0.25}).arc_to({0.0, 0.25}, 0.5 * std::numbers::pi);
  return revolve(p, edge);
}

TriMesh two_cylinder(double edge) {
  // Two coaxial cylinders, radii 0.35 and 0.2, stacked: one surface with a step.
  Profile p(Vec2(0.0, -0.5));
  p.line_to({0.35, -0.5}).line_to({0.35, 0.0}).line_to({0.2, 0.0}).line_to({0.2, 0.5}).line_to({0.0, 0.5});
  return revolve(p, edge);
}

TriMesh bowling_pin(double edge) {
  // Proportions of a ten-pin (15 in tall, 4.77 in wide at the belly, 2 in base), height 1.
  Profile p(Vec2(0.0, 0.0));
  p.line_to({0.067, 0.0});
  p.spline_through({{0.11, 0.06},
                    {0.15, 0.18},
                    {0.159, 0.26},
                    {0.145, 0.36},
                    {0.10, 0.50},
                    {0.065, 0.62},
                    {0.058, 0.68},
                    {0.068, 0.78},
                    {0.074, 0.85},
                    {0.064, 0.93},
                    {0.035, 0.985},
                    {0.0, 1.0}});
  return revolve(p, edge);
}

TriMesh mushroom(double edge) {
  // A tapering stem under a domed cap with a gently curved underside.
  Profile p(Vec2(0.0, 0.0));
  p.line_to({0.11, 0.0});
  p.spline_through({{0.1, 0.15}, {0.085, 0.3}, {0.08, 0.42}});
  p.spline_through({{0.25, 0.44}, {0.45, 0.47}});
  p.spline_through({{0.495, 0.51}, {0.47, 0.6}, {0.35, 0.75}, {0.18, 0.84}, {0.0, 0.87}});
  return revolve(p, edge);
}

TriMesh wine_glass(double edge) {
  // Foot, stem and a bowl with an inside: the profile runs up the outside, over the rim and down
  // the inside to the bowl's inner bottom (a second pole, above the stem).
  const double a = 0.27;    // outer bowl: ellipse with semi-axes a (radial), b (axial)
  const double b = 0.4;
  const double ai = 0.25;   // inner bowl: concentric, 0.02 thick at the side, 0.025 at the bottom
  const double bi = 0.375;
  const double stem_r = 0.03;
  const double stem_bottom = 0.09;
  const double stem_top = 0.39;
  const double phi0 = -std::acos(stem_r / a);  // where the stem meets the outer bowl
  const double yc = stem_top - b * std::sin(phi0);
  const double phi_rim = 25.0 * std::numbers::pi / 180.0;  // the rim: a little narrower than the belly
  const Vec2 rim_out(a * std::cos(phi_rim), yc + b * std::sin(phi_rim));
  const double phi_rim_in = std::asin((rim_out.y() - yc) / bi);
  const Vec2 rim_in(ai * std::cos(phi_rim_in), rim_out.y());

  Profile p(Vec2(0.0, 0.0));
  p.line_to({0.28, 0.0}).line_to({0.28, 0.02});
  p.bezier_to({0.04, 0.03}, {stem_r, stem_bottom});
  p.line_to({stem_r, stem_top});
  p.curve([=](double t) {
    const double ang = phi0 + t * (phi_rim - phi0);
    return Vec2(a * std::cos(ang), yc + b * std::sin(ang));
  });
  p.arc_to(0.5 * (rim_out + rim_in), std::numbers::pi);  // rounded rim
  p.curve([=](double t) {
    const double ang = phi_rim_in + t * (-0.5 * std::numbers::pi - phi_rim_in);
    return Vec2(t == 1.0 ? 0.0 : ai * std::cos(ang), yc + bi * std::sin(ang));
  });
  return revolve(p, edge);
}

// ---- Sweeps and extrusions ------------------------------------------------------------------

TriMesh hose(int resolution) {
  // Radius 0.04 along a gentle 3D S-curve about 1.35 long: length / width about 17.
  const auto curve = [](double t) {
    return Vec3(1.1 * (t - 0.5), 0.18 * std::sin(2.0 * std::numbers::pi * t), 0.1 * std::sin(std::numbers::pi * t));
  };
  return capped_tube(curve, 0.04, resolution);
}

// The letter G in the xy plane (reading from +z): a thick arc from 45 degrees round to 360,
// ending at mid-height on the right, under a bar that reaches in towards the centre. Both are
// structured grids (polar and Cartesian) sharing the arc's end, so the caps have no slivers.
PlanarMesh letter_g_region(double edge) {
  const double ro = 0.5;
  const double ri = 0.32;
  const double a0 = 0.25 * std::numbers::pi;
  const double span = 2.0 * std::numbers::pi - a0;
  const double bar_left = 0.08;
  const double bar_height = 0.12;
  const int na = std::max(2, segments_for(span * 0.5 * (ri + ro), edge));
  const int nr = segments_for(ro - ri, edge);
  const int n1 = segments_for(ri - bar_left, edge);
  const int ny = segments_for(bar_height, edge);

  PlanarMesh g;
  const auto cell = [&](int p00, int p10, int p11, int p01) {  // counter-clockwise quad
    const auto& pt = g.points;
    if ((pt[p00] - pt[p11]).squaredNorm() <= (pt[p10] - pt[p01]).squaredNorm()) {
      g.triangles.push_back({p00, p10, p11});
      g.triangles.push_back({p00, p11, p01});
    } else {
      g.triangles.push_back({p00, p10, p01});
      g.triangles.push_back({p10, p11, p01});
    }
  };
  // Arc: node (i, k) at angle a0 + span i / na, radius ri + (ro - ri) k / nr.
  const auto arc = [&](int i, int k) { return i * (nr + 1) + k; };
  for (int i = 0; i <= na; ++i)
    for (int k = 0; k <= nr; ++k) {
      const double r = ri + (ro - ri) * k / nr;
      const double t = a0 + span * i / na;
      g.points.push_back(i == na ? Vec2(r, 0.0) : Vec2(r * std::cos(t), r * std::sin(t)));
    }
  for (int i = 0; i < na; ++i)
    for (int k = 0; k < nr; ++k) cell(arc(i, k), arc(i, k + 1), arc(i + 1, k + 1), arc(i + 1, k));  // radial x angular = +z
  // Bar: x from bar_left to ro, y from 0 to bar_height; its bottom right is the arc's end.
  std::vector<double> xs;
  for (int q = 0; q < n1; ++q) xs.push_back(bar_left + (ri - bar_left) * q / n1);
  for (int k = 0; k <= nr; ++k) xs.push_back(ri + (ro - ri) * k / nr);
  const int nx = static_cast<int>(xs.size()) - 1;
  std::vector<int> bar((nx + 1) * (ny + 1));
  for (int iy = 0; iy <= ny; ++iy)
    for (int ix = 0; ix <= nx; ++ix) {
      if (iy == 0 && ix >= n1) {
        bar[iy * (nx + 1) + ix] = arc(na, ix - n1);
      } else {
        bar[iy * (nx + 1) + ix] = static_cast<int>(g.points.size());
        g.points.emplace_back(xs[ix], bar_height * iy / ny);
      }
    }
  const auto b = [&](int ix, int iy) { return bar[iy * (nx + 1) + ix]; };
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) cell(b(ix, iy), b(ix + 1, iy), b(ix + 1, iy + 1), b(ix, iy + 1));
  return g;
}

TriMesh letter_g(double edge) {
  const double depth = 0.16;
  return extrude(letter_g_region(edge), depth, segments_for(depth, edge));
}

TriMesh torus(double edge) {
  // Major radius 0.35, minor 0.15, in the xz plane.
  const double big = 0.35;
  const double small = 0.15;
  const int nu = ring_segments(big, edge);
  const int nv = ring_segments(small, edge);
  TriMesh mesh;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu;
      const double v = 2 * std::numbers::pi * j / nv;
      const double rr = big + small * std::cos(v);
      mesh.positions.emplace_back(rr * std::cos(u), small * std::sin(v), rr * std::sin(u));
    }
  const auto id = [&](int i, int j) { return (i % nu) * nv + j % nv; };
  // d/dv x d/du points outward, so the quad runs v first.
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      mesh.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  return mesh;
}

using Maker = TriMesh (*)(int resolution);

struct Entry {
  std::string name;
  Maker make;
  int min_resolution = 3;
};

constexpr int kMinResolution = 3;
constexpr int kMaxResolution = 2048;

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {"sphere", [](int r) { return sphere(1.0 / r); }},
      {"cube", [](int r) { return cube(r); }},
      {"cylinder", [](int r) { return cylinder(1.0 / r); }},
      {"cone", [](int r) { return cone(1.0 / r); }},
      {"capsule", [](int r) { return capsule(1.0 / r); }},
      {"bowling_pin", [](int r) { return bowling_pin(1.0 / r); }},
      {"hose", [](int r) { return hose(r); }},
      // Coarser, the chords of its 0.02-thick walls cut through each other.
      {"wine_glass", [](int r) { return wine_glass(1.0 / r); }, 8},
      {"mushroom", [](int r) { return mushroom(1.0 / r); }},
      {"prism", [](int r) { return prism(1.0 / r); }},
      {"decahedron", [](int r) { return decahedron(1.0 / r); }},
      {"letter_g", [](int r) { return letter_g(1.0 / r); }},
      {"hammer", [](int r) { return hammer(1.0 / r); }},
      {"two_cylinder", [](int r) { return two_cylinder(1.0 / r); }},
      {"torus", [](int r) { return torus(1.0 / r); }},
  };
  return entries;
}

const Entry& find_entry(std::string_view name) {
  const auto& entries = registry();
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.name == name; });
  if (it == entries.end()) {
    std::string list;
    for (const Entry& e : entries) list += (list.empty() ? "" : ", ") + e.name;
    throw InvalidInput("unknown shape '" + std::string(name) + "' (built-in shapes: " + list + ")");
  }
  return *it;
}

}  // namespace

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Entry& e : registry()) out.push_back(e.name);
    return out;
  }();
  return names;
}

int shape_min_resolution(std::string_view name) { return find_entry(name).min_resolution; }

TriMesh make_shape(std::string_view name, const ShapeOptions& options) {
  const Entry& entry = find_entry(name);
  const int lo = std::max(kMinResolution, entry.min_resolution);
  if (options.resolution < lo || options.resolution > kMaxResolution)
    throw InvalidInput("shape '" + entry.name + "': resolution " + std::to_string(options.resolution) +
                       " is outside [" + std::to_string(lo) + ", " + std::to_string(kMaxResolution) + "]");
  TriMesh mesh = entry.make(options.resolution);
  const Vec3 shift = bounding_box(mesh).center();
  for (Vec3& p : mesh.positions) p -= shift;
  return mesh;
}

}  // namespace mm
