#include "io/results/vtu_writer.hpp"

#include <charconv>
#include <sstream>

#include "fem/number_format.hpp"

namespace sloshfem {
namespace {

std::string number(double x) { return round_trip_number(x); }

}  // namespace

std::string mesh_to_vtu(const LiquidMesh& mesh, const PointFields& fields) {
  const Eigen::Index nv = mesh.vertices.rows(), nt = mesh.tetrahedra.rows(), nb = mesh.facets.rows();
  std::vector<int> point_tag(nv, 0);
  for (Eigen::Index f = 0; f < nb; ++f)
    for (int k = 0; k < 3; ++k) point_tag[mesh.facets(f, k)] |= mesh.facet_tags[f];
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << nv << "\" NumberOfCells=\"" << nt + nb << "\">\n";
  o << "<PointData Scalars=\"boundary_tag\">\n<DataArray type=\"Int32\" Name=\"boundary_tag\" format=\"ascii\">\n";
  for (int t : point_tag) o << t << '\n';
  o << "</DataArray>\n";
  for (const auto& [name, values] : fields) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (Eigen::Index i = 0; i < nv; ++i) o << number(values[i]) << '\n';
    o << "</DataArray>\n";
  }
  o << "</PointData>\n<CellData Scalars=\"region\">\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < nt; ++t) o << "1\n";
  for (Eigen::Index f = 0; f < nb; ++f) o << "0\n";
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"boundary_tag\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < nt; ++t) o << "0\n";
  for (Eigen::Index f = 0; f < nb; ++f) o << mesh.facet_tags[f] << '\n';
  o << "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Eigen::Index i = 0; i < nv; ++i)
    o << number(mesh.vertices(i, 0)) << ' ' << number(mesh.vertices(i, 1)) << ' ' << number(mesh.vertices(i, 2)) << '\n';
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < nt; ++t)
    o << mesh.tetrahedra(t, 0) << ' ' << mesh.tetrahedra(t, 1) << ' ' << mesh.tetrahedra(t, 2) << ' '
      << mesh.tetrahedra(t, 3) << '\n';
  for (Eigen::Index f = 0; f < nb; ++f) o << mesh.facets(f, 0) << ' ' << mesh.facets(f, 1) << ' ' << mesh.facets(f, 2) << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  long offset = 0;
  for (Eigen::Index t = 0; t < nt; ++t) o << (offset += 4) << '\n';
  for (Eigen::Index f = 0; f < nb; ++f) o << (offset += 3) << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < nt; ++t) o << "10\n";
  for (Eigen::Index f = 0; f < nb; ++f) o << "5\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return o.str();
}

}  // namespace sloshfem
