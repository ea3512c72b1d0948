#include "engine/io/xdmf.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/io/atomic_file.hpp"

namespace froth {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// A dataset of the trajectory file: `dims` its full extent, `type` an XDMF NumberType.
struct Source {
  std::string dataset;
  std::string dims;
  const char* type;
  int precision;
};

std::string hdf_item(const std::string& file, const Source& source) {
  std::ostringstream item;
  item << "<DataItem Dimensions=\"" << source.dims << "\" NumberType=\"" << source.type << "\" Precision=\""
       << source.precision << "\" Format=\"HDF\">" << file << ":/" << source.dataset << "</DataItem>";
  return item.str();
}

// Frame `frame` of a time series [frames, N, rest...] as an item of `result_dims` ("N 3", "N 9", "N").
std::string frame_slab(const std::string& file, const Source& source, std::size_t frame, std::size_t particles,
                       const std::vector<std::size_t>& rest, const std::string& result_dims) {
  std::ostringstream start, stride, count;
  start << frame << " 0";
  stride << "1 1";
  count << "1 " << particles;
  for (std::size_t extent : rest) {
    start << " 0";
    stride << " 1";
    count << " " << extent;
  }
  std::ostringstream item;
  item << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << result_dims << "\" Type=\"HyperSlab\">"
       << "<DataItem Dimensions=\"3 " << 2 + rest.size() << "\" Format=\"XML\">" << start.str() << " "
       << stride.str() << " " << count.str() << "</DataItem>" << hdf_item(file, source) << "</DataItem>";
  return item.str();
}

std::string attribute(const std::string& name, const char* kind, const std::string& item) {
  std::ostringstream xml;
  xml << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"Node\">\n        " << item
      << "\n      </Attribute>\n";
  return xml.str();
}

std::string box_grid(const TrajectoryFrameData& frame) {
  const double lx = frame.lengths[0], ly = frame.lengths[1], lz = frame.lengths[2], xy = frame.tilt;
  std::string corners;
  for (double z : {0.0, lz})
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {lx, 0.0}, {lx + xy, ly}, {xy, ly}})
      corners += number(x) + " " + number(y) + " " + number(z) + " ";
  corners.pop_back();
  return "    <Grid Name=\"box\" GridType=\"Uniform\">\n"
         "      <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"1\">"
         "<DataItem Dimensions=\"1 8\" NumberType=\"Int\" Format=\"XML\">0 1 2 3 4 5 6 7</DataItem></Topology>\n"
         "      <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"8 3\" NumberType=\"Float\" Precision=\"8\" "
         "Format=\"XML\">" + corners + "</DataItem></Geometry>\n"
         "    </Grid>\n";
}

}  // namespace

std::string xdmf_sidecar_path(const std::string& trajectory_path) {
  return std::filesystem::path(trajectory_path).replace_extension(".xdmf").string();
}

std::string xdmf_document(const TrajectoryReader& trajectory) {
  const TrajectoryLayout& layout = trajectory.layout();
  const std::string file = std::filesystem::path(trajectory.path()).filename().string();
  const std::size_t n = layout.particles;
  const std::string frames = std::to_string(layout.frames), count = std::to_string(n);
  const Source position{"particles/all/position/value", frames + " " + count + " 3", "Float", 4};
  const Source velocity{"particles/all/velocity/value", frames + " " + count + " 3", "Float", 4};
  const Source stress{"observables/particle_stress/value", frames + " " + count + " 3 3", "Float", 4};
  const Source radius{"particles/all/radius", count, "Float", 8};
  const Source species{"particles/all/species", count, "Int", 4};
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"trajectory\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < layout.frames; ++k) {
    const TrajectoryFrameData frame = trajectory.frame(k);
    xml << "  <Grid Name=\"frame " << k << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        << "    <Time Value=\"" << number(frame.time) << "\"/>\n"
        << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
        << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
        << "      <Geometry GeometryType=\"XYZ\">" << frame_slab(file, position, k, n, {3}, count + " 3")
        << "</Geometry>\n"
        << attribute("radius", "Scalar", hdf_item(file, radius))
        << attribute("species", "Scalar", hdf_item(file, species));
    if (layout.has_velocity)
      xml << attribute("velocity", "Vector", frame_slab(file, velocity, k, n, {3}, count + " 3"));
    if (layout.has_particle_stress)
      xml << attribute("stress", "Tensor", frame_slab(file, stress, k, n, {3, 3}, count + " 9"));
    for (const std::string& name : layout.particle_observables) {
      const Source field{"observables/" + name + "/value", frames + " " + count, "Float", 4};
      xml << attribute(name, "Scalar", frame_slab(file, field, k, n, {}, count));
    }
    xml << "    </Grid>\n" << box_grid(frame) << "  </Grid>\n";
  }
  xml << "</Grid>\n</Domain>\n</Xdmf>\n";
  return xml.str();
}

std::string write_xdmf_sidecar(const std::string& trajectory_path) {
  const TrajectoryReader trajectory(trajectory_path);
  const std::string path = xdmf_sidecar_path(trajectory_path);
  write_text_atomically(path, xdmf_document(trajectory));
  return path;
}

}  // namespace froth
