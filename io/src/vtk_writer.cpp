// ParaView output (layout and rules in vtk_writer.hpp).
#include "gcm/io/vtk_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "vtk_names.hpp"

namespace gcm::io {
namespace {

constexpr int kVtkVertex = 1;  // VTK cell type ids (vtkCellType.h)
constexpr int kVtkLine = 3;

constexpr std::string_view byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

template <class T>
constexpr std::string_view vtk_type_name() {
  if constexpr (std::is_same_v<T, double>) {
    return "Float64";
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return "Int32";
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return "UInt8";
  } else {
    static_assert(sizeof(T) == 0, "no VTK type for T");
  }
}

// One VTK XML file being assembled: the XML head in `xml_`, the binary payload of
// every appended array in `data_`. Each array is one block: its byte count as UInt64,
// then the values in host byte order; the array's `offset` is where its block starts.
class VtkXmlBuilder {
 public:
  VtkXmlBuilder(std::string_view type, std::string_view comment) {
    xml_ = fmt::format(
        "<?xml version=\"1.0\"?>\n<!-- {} -->\n"
        "<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n",
        comment, type, byte_order());
  }

  void line(std::string_view text) {
    xml_ += text;
    xml_ += '\n';
  }

  /// An inline ASCII FieldData array of one or more values (small metadata, readable
  /// with `head`). Doubles print as the shortest text that reads back exactly.
  template <class T>
  void field(std::string_view name, std::span<const T> values) {
    xml_ += fmt::format(
        "      <DataArray type=\"{}\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"ascii\">{}"
        "</DataArray>\n",
        vtk_type_name<T>(), name, values.size(), fmt::join(values, " "));
  }
  template <class T>
  void field(std::string_view name, T value) {
    field(name, std::span<const T>(&value, 1));
  }

  /// An appended array of values.size() / components tuples.
  template <class T>
  void array(std::string_view name, std::span<const T> values, int components = 1) {
    const std::string components_attribute =
        components == 1 ? std::string() : fmt::format(" NumberOfComponents=\"{}\"", components);
    xml_ += fmt::format(
        "        <DataArray type=\"{}\" Name=\"{}\"{} format=\"appended\" offset=\"{}\"/>\n",
        vtk_type_name<T>(), name, components_attribute, data_.size());
    const std::uint64_t bytes = values.size_bytes();
    append_bytes(&bytes, sizeof bytes);
    append_bytes(values.data(), values.size_bytes());
  }

  /// The whole file: head, then the raw block (introduced by '_' as the format wants).
  std::string finish() && {
    std::string file = std::move(xml_);
    file.reserve(file.size() + data_.size() + 64);
    file += "  <AppendedData encoding=\"raw\">\n   _";
    file += data_;
    file += "\n  </AppendedData>\n</VTKFile>\n";
    return file;
  }

 private:
  void append_bytes(const void* bytes, std::size_t count) {
    if (count > 0) data_.append(static_cast<const char*>(bytes), count);  // data() may be null
  }

  std::string xml_;
  std::string data_;
};

// FieldData common to the three files of a frame.
void frame_fields(VtkXmlBuilder& file, const Frame& frame) {
  file.line("    <FieldData>");
  file.field<std::int32_t>("step", frame.step);
  file.field("relative_density", frame.relative_density);
  file.field("z_lower", frame.die.z_lower);
  file.field("z_upper", frame.die.z_upper);
  file.field("die_radius", frame.die.radius);
  // VTK's ASCII parser reads no "inf": a frame whose residual was never computed
  // (+inf) goes without it rather than making the whole file unreadable.
  if (std::isfinite(frame.residual)) file.field("residual", frame.residual);
  file.field<std::int32_t>("converged", frame.converged ? 1 : 0);
}

std::string frame_comment(const Frame& frame) {
  return fmt::format("gcm frame: step {}, relative density {}, law {}", frame.step,
                     frame.relative_density, frame.law);
}

/// The first inconsistency that would make the files wrong; "" when there is none.
std::string frame_problem(const Frame& frame, const std::vector<Material>& materials) {
  const Packing& packing = frame.packing;
  const ContactSet& contacts = frame.contacts;
  const Eigen::Index n = packing.radii.size();
  if (packing.positions.cols() != n || static_cast<Eigen::Index>(packing.material.size()) != n) {
    return "particle positions, radii and materials: sizes disagree";
  }
  const std::size_t m = contacts.i.size();
  if (contacts.j.size() != m || contacts.overlap.size() != m || contacts.nonlocal.size() != m ||
      contacts.force.size() != m || contacts.radius.size() != m) {
    return "contact arrays: sizes disagree";
  }
  for (std::size_t k = 0; k < packing.material.size(); ++k) {
    const int index = packing.material[k];
    if (index < 0 || static_cast<std::size_t>(index) >= materials.size()) {
      return fmt::format("particle {}: material {} outside the {} materials", k, index,
                         materials.size());
    }
  }
  for (std::size_t c = 0; c < m; ++c) {
    const int i = contacts.i[c];
    const int j = contacts.j[c];
    if (i < 0 || i >= n) return fmt::format("contact {}: particle {} out of range", c, i);
    if (!(j == kLowerPunch || j == kUpperPunch || j == kDieWall || (j > i && j < n))) {
      return fmt::format("contact {}: partner {} is neither a particle in ({}, {}) nor a wall id",
                         c, j, i, n);
    }
  }
  return {};
}

int contact_kind(int partner) {
  switch (partner) {
    case kLowerPunch:
      return kVtkLowerPunchContact;
    case kUpperPunch:
      return kVtkUpperPunchContact;
    case kDieWall:
      return kVtkDieWallContact;
    default:
      return kVtkPairContact;
  }
}

/// Where a sphere centred at `centre` touches wall `wall`: its foot on the wall.
Eigen::Vector3d wall_foot(const Eigen::Vector3d& centre, int wall, const Die& die) {
  switch (wall) {
    case kLowerPunch:
      return {centre.x(), centre.y(), die.z_lower};
    case kUpperPunch:
      return {centre.x(), centre.y(), die.z_upper};
    default: {
      const double r = std::hypot(centre.x(), centre.y());
      if (r == 0.0) return {die.radius, 0.0, centre.z()};  // any point of the ring will do
      return {die.radius * centre.x() / r, die.radius * centre.y() / r, centre.z()};
    }
  }
}

double mean_pair_force(const ContactSet& contacts) {
  double sum = 0.0;
  int count = 0;
  for (int c = 0; c < contacts.size(); ++c) {
    if (is_wall(contacts.j[c])) continue;
    sum += contacts.force[c];
    ++count;
  }
  return count == 0 ? 0.0 : sum / count;
}

std::string particles_file(const Frame& frame, const std::vector<Material>& materials) {
  const Packing& packing = frame.packing;
  const ContactSet& contacts = frame.contacts;
  const int n = packing.size();
  std::vector<std::int32_t> id(n), material(n), coordination(n, 0), wall_contacts(n, 0);
  for (int k = 0; k < n; ++k) {
    id[k] = k;
    material[k] = packing.material[k];
  }
  for (int c = 0; c < contacts.size(); ++c) {
    if (is_wall(contacts.j[c])) {
      ++wall_contacts[contacts.i[c]];
    } else {
      ++coordination[contacts.i[c]];
      ++coordination[contacts.j[c]];
    }
  }
  const Eigen::Matrix3Xd net_force = contact_net_forces(frame);
  // A vertex cell per sphere: with cells, every ParaView filter (Threshold, Extract
  // Selection) and the Surface representation work on the particles, not only glyphs.
  std::vector<std::int32_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, kVtkVertex);
  for (int k = 0; k < n; ++k) {
    connectivity[k] = k;
    offsets[k] = k + 1;
  }
  std::vector<double> young_modulus, poisson_ratio;
  for (const Material& entry : materials) {
    young_modulus.push_back(entry.young_modulus);
    poisson_ratio.push_back(entry.poisson_ratio);
  }

  VtkXmlBuilder file("UnstructuredGrid", frame_comment(frame));
  file.line("  <UnstructuredGrid>");
  frame_fields(file, frame);
  file.field<double>("young_modulus", young_modulus);
  file.field<double>("poisson_ratio", poisson_ratio);
  file.line("    </FieldData>");
  file.line(fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", n, n));
  file.line("      <PointData Scalars=\"radius\" Vectors=\"net_force\">");
  file.array<std::int32_t>("id", id);
  file.array("radius", std::span<const double>(packing.radii.data(), packing.radii.size()));
  file.array<std::int32_t>("material", material);
  file.array<std::int32_t>("coordination", coordination);
  file.array<std::int32_t>("wall_contacts", wall_contacts);
  file.array("net_force", std::span<const double>(net_force.data(), net_force.size()), 3);
  file.line("      </PointData>");
  file.line("      <Points>");
  file.array("Points", std::span<const double>(packing.positions.data(), packing.positions.size()),
             3);
  file.line("      </Points>");
  file.line("      <Cells>");
  file.array<std::int32_t>("connectivity", connectivity);
  file.array<std::int32_t>("offsets", offsets);
  file.array<std::uint8_t>("types", types);
  file.line("      </Cells>");
  file.line("    </Piece>");
  file.line("  </UnstructuredGrid>");
  return std::move(file).finish();
}

std::string contacts_file(const Frame& frame) {
  const Packing& packing = frame.packing;
  const ContactSet& contacts = frame.contacts;
  const int n = packing.size();
  const int m = contacts.size();
  const double mean = mean_pair_force(contacts);

  // Points: the centres, then the wall feet in contact order.
  std::vector<double> points(packing.positions.data(),
                             packing.positions.data() + packing.positions.size());
  std::vector<std::int32_t> connectivity, offsets(m), kind(m), i(contacts.i), j(contacts.j);
  std::vector<std::uint8_t> types(m, kVtkLine);
  std::vector<double> force_ratio(m);
  connectivity.reserve(2 * static_cast<std::size_t>(m));
  int next_point = n;
  for (int c = 0; c < m; ++c) {
    const int partner = contacts.j[c];
    connectivity.push_back(contacts.i[c]);
    if (is_wall(partner)) {
      const Eigen::Vector3d foot =
          wall_foot(packing.positions.col(contacts.i[c]), partner, frame.die);
      points.insert(points.end(), foot.data(), foot.data() + 3);
      connectivity.push_back(next_point++);
    } else {
      connectivity.push_back(partner);
    }
    offsets[c] = 2 * (c + 1);
    kind[c] = contact_kind(partner);
    force_ratio[c] = mean > 0.0 ? contacts.force[c] / mean : 0.0;
  }

  VtkXmlBuilder file("UnstructuredGrid", frame_comment(frame));
  file.line("  <UnstructuredGrid>");
  frame_fields(file, frame);
  file.field("mean_pair_force", mean);
  file.line("    </FieldData>");
  file.line(fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", next_point, m));
  file.line("      <CellData Scalars=\"force\">");
  file.array<double>("force", contacts.force);
  file.array<double>("overlap", contacts.overlap);
  file.array<double>("nonlocal", contacts.nonlocal);
  file.array<double>("radius", contacts.radius);
  file.array<std::int32_t>("kind", kind);
  file.array<double>("force_ratio", force_ratio);
  file.array<std::int32_t>("i", i);
  file.array<std::int32_t>("j", j);
  file.line("      </CellData>");
  file.line("      <Points>");
  file.array<double>("Points", points, 3);
  file.line("      </Points>");
  file.line("      <Cells>");
  file.array<std::int32_t>("connectivity", connectivity);
  file.array<std::int32_t>("offsets", offsets);
  file.array<std::uint8_t>("types", types);
  file.line("      </Cells>");
  file.line("    </Piece>");
  file.line("  </UnstructuredGrid>");
  return std::move(file).finish();
}

std::string walls_file(const Frame& frame) {
  const Die& die = frame.die;
  const WallForces forces = wall_forces(frame.contacts);
  constexpr int k = kWallSegments;
  // Points 0..k-1: the ring at z_lower, k..2k-1: the ring at z_upper, counterclockwise
  // seen from +z, so that a ring in that order has normal +z.
  std::vector<double> points;
  points.reserve(6 * k);
  for (const double z : {die.z_lower, die.z_upper}) {
    for (int s = 0; s < k; ++s) {
      const double angle = 2.0 * std::numbers::pi * s / k;
      points.insert(points.end(), {die.radius * std::cos(angle), die.radius * std::sin(angle), z});
    }
  }
  std::vector<std::int32_t> connectivity, offsets, kind;
  std::vector<double> wall_force, pressure;
  const auto add_polygon = [&](const std::vector<std::int32_t>& vertices, int wall_kind,
                               double total, double area) {
    connectivity.insert(connectivity.end(), vertices.begin(), vertices.end());
    offsets.push_back(static_cast<std::int32_t>(connectivity.size()));
    kind.push_back(wall_kind);
    wall_force.push_back(total);
    pressure.push_back(total / area);
  };
  std::vector<std::int32_t> ring(k);
  // Lower punch: clockwise seen from +z, normal -z (out of the die).
  for (int s = 0; s < k; ++s) ring[s] = k - 1 - s;
  add_polygon(ring, kVtkLowerPunchContact, forces.lower_punch, die.punch_area());
  // Upper punch: counterclockwise, normal +z.
  for (int s = 0; s < k; ++s) ring[s] = k + s;
  add_polygon(ring, kVtkUpperPunchContact, forces.upper_punch, die.punch_area());
  // Die wall: quads (lower s, lower s+1, upper s+1, upper s), normal radially outward.
  for (int s = 0; s < k; ++s) {
    const int t = (s + 1) % k;
    add_polygon({s, t, k + t, k + s}, kVtkDieWallContact, forces.die_wall, die.wall_area());
  }

  VtkXmlBuilder file("PolyData", frame_comment(frame));
  file.line("  <PolyData>");
  frame_fields(file, frame);
  file.line("    </FieldData>");
  file.line(
      fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                  "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">",
                  2 * k, offsets.size()));
  file.line("      <CellData Scalars=\"kind\">");
  file.array<std::int32_t>("kind", kind);
  file.array<double>("wall_force", wall_force);
  file.array<double>("pressure", pressure);
  file.line("      </CellData>");
  file.line("      <Points>");
  file.array<double>("Points", points, 3);
  file.line("      </Points>");
  file.line("      <Polys>");
  file.array<std::int32_t>("connectivity", connectivity);
  file.array<std::int32_t>("offsets", offsets);
  file.line("      </Polys>");
  file.line("    </Piece>");
  file.line("  </PolyData>");
  return std::move(file).finish();
}

void create_vtk_dir(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(vtk_dir(dir), error);
  if (error) {
    throw IoError(
        detail::system_error_text(vtk_dir(dir), "cannot create directory", error.value()));
  }
}

}  // namespace

std::filesystem::path vtk_dir(const std::filesystem::path& dir) {
  return dir / "vtk";
}

VtkFrameFiles vtk_frame_files(const std::filesystem::path& dir, int step) {
  const std::filesystem::path base = vtk_dir(dir);
  VtkFrameFiles files;
  for (const detail::VtkSeriesName& series : detail::kVtkSeriesNames) {
    files.*series.file = base / fmt::format("{}-{:0{}}{}", series.stem, step,
                                            detail::kVtkStepDigits, series.extension);
  }
  return files;
}

Eigen::Matrix3Xd contact_net_forces(const Frame& frame) {
  const Eigen::Matrix3Xd& x = frame.packing.positions;
  const ContactSet& contacts = frame.contacts;
  Eigen::Matrix3Xd net = Eigen::Matrix3Xd::Zero(3, x.cols());
  for (int c = 0; c < contacts.size(); ++c) {
    const int i = contacts.i[c];
    const int j = contacts.j[c];
    const double p = contacts.force[c];
    switch (j) {
      case kLowerPunch:
        net(2, i) += p;
        break;
      case kUpperPunch:
        net(2, i) -= p;
        break;
      case kDieWall: {
        const double r = std::hypot(x(0, i), x(1, i));
        if (r > 0.0) {
          net(0, i) -= p * x(0, i) / r;
          net(1, i) -= p * x(1, i) / r;
        }
        break;
      }
      default: {
        const Eigen::Vector3d d = x.col(i) - x.col(j);
        const double length = d.norm();
        if (length > 0.0) {
          const Eigen::Vector3d push = (p / length) * d;
          net.col(i) += push;
          net.col(j) -= push;
        }
      }
    }
  }
  return net;
}

void write_vtk_frame(const std::filesystem::path& dir, const Frame& frame,
                     const std::vector<Material>& materials) {
  if (const std::string problem = frame_problem(frame, materials); !problem.empty()) {
    throw std::invalid_argument(fmt::format("write_vtk_frame, step {}: {}", frame.step, problem));
  }
  create_vtk_dir(dir);
  const VtkFrameFiles files = vtk_frame_files(dir, frame.step);
  detail::write_file_atomically(files.particles, particles_file(frame, materials));
  detail::write_file_atomically(files.contacts, contacts_file(frame));
  detail::write_file_atomically(files.walls, walls_file(frame));
}

int write_vtk_series(const std::filesystem::path& dir, const std::vector<FrameRecord>& frames) {
  std::vector<const FrameRecord*> listed;
  for (const FrameRecord& record : frames) {
    const VtkFrameFiles files = vtk_frame_files(dir, record.step);
    std::error_code error;
    if (std::filesystem::exists(files.particles, error) &&
        std::filesystem::exists(files.contacts, error) &&
        std::filesystem::exists(files.walls, error)) {
      listed.push_back(&record);
    }
  }
  std::sort(listed.begin(), listed.end(),
            [](const FrameRecord* a, const FrameRecord* b) { return a->step < b->step; });
  create_vtk_dir(dir);
  // The series sit next to the frame files, so the DataSet names are bare file names:
  // the run directory can be moved or copied whole.
  const auto write = [&](std::string_view series, auto member) {
    std::string text = fmt::format(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"{}\">\n  <Collection>\n",
        byte_order());
    for (const FrameRecord* record : listed) {
      const VtkFrameFiles files = vtk_frame_files(dir, record->step);
      text += fmt::format(
          "    <!-- step {}: relative density {} -->\n"
          "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
          record->step, record->relative_density, record->step,
          (files.*member).filename().string());
    }
    text += "  </Collection>\n</VTKFile>\n";
    detail::write_file_atomically(vtk_dir(dir) / series, text);
  };
  for (const detail::VtkSeriesName& name : detail::kVtkSeriesNames) {
    write(std::string(name.stem) + ".pvd", name.file);
  }
  return static_cast<int>(listed.size());
}

void append_vtk_frame(const RunDirectory& run, const Frame& frame,
                      const std::vector<Material>& materials) {
  write_vtk_frame(run.dir(), frame, materials);
  write_vtk_series(run.dir(), run.manifest().frames);
}

}  // namespace gcm::io
