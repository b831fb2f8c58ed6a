#pragma once
// Private CGAL typedef stack (never included from public headers).
// Inexact constructions are enough: sites are integer pixel centres and every constructed value
// (circumcentres, radii) is only used as a measurement, never fed back into predicates.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace ag::cgal {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int32_t, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int32_t, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
using CPoint = K::Point_2;

} // namespace ag::cgal
