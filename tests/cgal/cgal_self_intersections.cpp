// cgal_self_intersections.cpp - an independent count of a mesh's
// self-intersecting triangle pairs, for test_cgal_self_intersections.sh:
// CGAL's Polygon_mesh_processing::self_intersections (exact predicates,
// Epick kernel) on a PLY/OFF/OBJ file read as a polygon soup and built
// into a Surface_mesh with the file's vertex and face order.
// Usage: cgal_self_intersections MESH
// Prints "pairs N" (pairs of distinct faces) and "degenerate D" (faces CGAL
// reports as a pair with themselves); exit 2 when the file cannot be read or
// is not a polygon mesh (non-manifold or inconsistently oriented).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh.h>

#include <cstdio>
#include <iterator>
#include <utility>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::face_descriptor Face;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: cgal_self_intersections MESH\n");
        return 2;
    }
    std::vector<K::Point_3> points;
    std::vector<std::vector<std::size_t>> polygons;
    if (!CGAL::IO::read_polygon_soup(argv[1], points, polygons)) {
        std::fprintf(stderr, "%s: cannot read the mesh\n", argv[1]);
        return 2;
    }
    if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
        std::fprintf(stderr, "%s: not a polygon mesh (non-manifold or misoriented)\n", argv[1]);
        return 2;
    }
    Mesh mesh;
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
    if (mesh.number_of_faces() != polygons.size() || mesh.number_of_vertices() > points.size()) {
        std::fprintf(stderr, "%s: the Surface_mesh lost faces\n", argv[1]);
        return 2;
    }
    std::vector<std::pair<Face, Face>> pairs;
    PMP::self_intersections(mesh, std::back_inserter(pairs));
    std::size_t distinct = 0, degenerate = 0;
    for (const auto &p : pairs)
        (p.first == p.second ? degenerate : distinct)++;
    std::printf("pairs %zu\ndegenerate %zu\n", distinct, degenerate);
    return 0;
}
