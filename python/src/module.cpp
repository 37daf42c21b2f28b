// geograsp._geograsp: the thin layer between numpy and the C++ library. The
// friendly API (classes, docstrings, Open3D) is Python, in geograsp/__init__.py;
// this file only moves arrays in and out, releases the GIL while computing and
// turns the library's exceptions into Python ones.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <dlfcn.h>

#include <filesystem>

#include "geograsp/geograsp.hpp"
#include "lccp/plugin.hpp"

namespace py = pybind11;

namespace {

PyObject* g_error = nullptr;         // geograsp.Error(RuntimeError)
PyObject* g_input_error = nullptr;   // geograsp.InputError(Error, ValueError)
PyObject* g_config_error = nullptr;  // geograsp.ConfigError(Error, ValueError)

using Points = py::array_t<float, py::array::c_style | py::array::forcecast>;
using Matrix = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> to_array(const Eigen::Isometry3d& T) {
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = T.matrix()(r, c);
  return out;
}

Eigen::Isometry3d to_isometry(const Matrix& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw geograsp::ConfigError(std::string(what) + " must be 4 x 4");
  auto m = a.unchecked<2>();
  Eigen::Isometry3d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m(r, c);
  return T;
}

// A cloud as a dict of arrays (read_cloud's answer).
py::dict cloud_dict(const geograsp::LoadedCloud& in) {
  const geograsp::Cloud& c = in.cloud;
  py::dict d;
  Points points({py::ssize_t(c.size()), py::ssize_t(3)});
  if (!c.points.empty()) std::memcpy(points.mutable_data(), c.points.data(), c.points.size() * sizeof(geograsp::Vec3));
  d["points"] = points;
  d["rgba"] = c.rgba.empty() ? py::object(py::none()) : py::object(py::array_t<std::uint32_t>(py::ssize_t(c.rgba.size()), c.rgba.data()));
  d["labels"] = c.labels.empty() ? py::object(py::none()) : py::object(py::array_t<std::uint32_t>(py::ssize_t(c.labels.size()), c.labels.data()));
  d["width"] = c.width;
  d["height"] = c.height;
  d["path"] = in.path;
  d["format"] = in.format;
  d["fields"] = in.fields;
  d["viewpoint"] = in.has_viewpoint ? py::object(to_array(in.T_cloud_sensor)) : py::object(py::none());
  return d;
}

// cluster.method = lccp: PCL's LCCP from its plugin, loaded the first time a call asks for it
// (lib/lccp/plugin.hpp): geograsp-lccp.so beside this module (installed), or build/lib/geograsp-lccp.so
// (this module in build/python/geograsp); or GEOGRASP_LCCP_PLUGIN's file.
void load_lccp() {
  std::vector<std::string> paths;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&load_lccp), &self) && self.dli_fname) {
    const std::filesystem::path here = std::filesystem::path(self.dli_fname).parent_path();
    paths.push_back((here / "geograsp-lccp.so").string());
    paths.push_back((here.parent_path().parent_path() / "lib" / "geograsp-lccp.so").string());
  }
  geograsp::load_lccp_plugin(paths);
}

// The whole method on (N, 3) float32 points; returns the CLI's document as
// JSON text, the per-point labels, each object's input indices and its mirrored
// hidden side (M x 3 float32, camera frame; 0 x 3 when it was not completed).
py::tuple compute(const Points& points, std::uint32_t width, std::uint32_t height,
                  const py::object& viewpoint, const geograsp::Settings& shared, const std::string& name,
                  const std::string& format, const std::vector<std::string>& fields) {
  const geograsp::Settings settings = shared;  // another Python thread may change the object meanwhile
  if (settings.cluster.method == "lccp") load_lccp();
  if (points.ndim() != 2 || points.shape(1) != 3) throw geograsp::InputError(name, "points must be N x 3");
  if (points.shape(0) == 0) throw geograsp::InputError(name, "no points");
  geograsp::LoadedCloud in;  // what the JSON document says of the input; the points stay in the array
  in.path = name;
  in.format = format;
  in.fields = fields;
  geograsp::Cloud& c = in.cloud;
  const std::size_t n = std::size_t(points.shape(0));
  if (double(n) > settings.input.max_points)
    throw geograsp::InputError(name, std::to_string(n) + " points, more than input.max_points (" +
                                         std::to_string(std::int64_t(settings.input.max_points)) + ")");
  if (height > 1) {
    if (std::size_t(width) * height != n)
      throw geograsp::InputError(name, "organized as " + std::to_string(height) + " x " + std::to_string(width) +
                                           " but " + std::to_string(n) + " points");
    c.width = width, c.height = height;
  } else {
    c.width = std::uint32_t(n), c.height = 1;
  }
  // The caller's float32 C-contiguous array, read in place (no copy): the
  // library copies it once, into the camera frame. compute_grasps (Python)
  // keeps the array alive for the call.
  const geograsp::PointsView view{points.data(), n, 3, c.width, c.height};
  std::optional<Eigen::Isometry3d> T_cloud_sensor;
  if (!viewpoint.is_none()) {
    in.T_cloud_sensor = to_isometry(viewpoint.cast<Matrix>(), "viewpoint");
    in.has_viewpoint = true;
    T_cloud_sensor = in.T_cloud_sensor;
  }
  geograsp::SceneResult result;
  std::string text;
  {
    py::gil_scoped_release release;  // other Python threads run meanwhile
    result = geograsp::compute_grasps(view, geograsp::camera_frame(view, T_cloud_sensor, settings.input), settings);
    if (result.finite_points == 0)
      throw geograsp::InputError(name, "no finite point (every point has a NaN or an infinite coordinate)");
    text = geograsp::json_text(geograsp::scene_json(in, result, settings));
  }
  py::list indices, hidden;
  for (const geograsp::ObjectResult& o : result.objects) {
    indices.append(py::array_t<std::uint32_t>(py::ssize_t(o.indices.size()), o.indices.data()));
    py::array_t<float> back({py::ssize_t(o.hidden_points.size()), py::ssize_t(3)});
    auto out = back.mutable_unchecked<2>();
    for (std::size_t i = 0; i < o.hidden_points.size(); ++i)
      for (int c = 0; c < 3; ++c) out(py::ssize_t(i), c) = o.hidden_points[i][c];
    hidden.append(std::move(back));
  }
  // The labels move into the array (no copy): a capsule owns the vector.
  auto* labels = new std::vector<std::uint32_t>(std::move(result.labels));
  py::capsule owner(labels, [](void* p) { delete static_cast<std::vector<std::uint32_t>*>(p); });
  return py::make_tuple(text, py::array_t<std::uint32_t>(py::ssize_t(labels->size()), labels->data(), owner), indices,
                        hidden);
}

}  // namespace

PYBIND11_MODULE(_geograsp, m) {
  m.doc() = "geograsp's C++ core (use the geograsp package, not this module)";
  // As geograsp-cli does: keep large freed blocks in the heap, so that the
  // next call reuses warm pages instead of faulting fresh ones in (5 ms of
  // page faults per 640 x 480 cloud on this machine's VM). The process keeps
  // its peak heap instead of returning it. GEOGRASP_TUNE_MALLOC=0 leaves
  // glibc's defaults alone.
  if (const char* tune = std::getenv("GEOGRASP_TUNE_MALLOC"); !tune || std::string(tune) != "0") {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
  g_error = PyErr_NewException("geograsp.Error", PyExc_RuntimeError, nullptr);
  g_input_error = PyErr_NewException("geograsp.InputError", py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  g_config_error = PyErr_NewException("geograsp.ConfigError", py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  m.attr("Error") = py::handle(g_error);
  m.attr("InputError") = py::handle(g_input_error);
  m.attr("ConfigError") = py::handle(g_config_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const geograsp::InputError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const geograsp::ConfigError& e) {
      PyErr_SetString(g_config_error, e.what());
    } catch (const geograsp::Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
  m.attr("version") = geograsp::kVersion;
  m.attr("schema") = geograsp::kSchema;

  py::class_<geograsp::Settings>(m, "Settings")
      .def(py::init<>())
      .def("copy", [](const geograsp::Settings& s) { return geograsp::Settings(s); })
      .def("apply_json", [](geograsp::Settings& s, const std::string& text, const std::string& origin) {
             const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
             if (doc.is_discarded()) throw geograsp::ConfigError(origin + ": not JSON");
             geograsp::apply_config(s, doc, origin);
           })
      .def("apply_file", [](geograsp::Settings& s, const std::string& path) { geograsp::apply_config_file(s, path); })
      .def("apply", [](geograsp::Settings& s, const std::string& assignment) {
             geograsp::apply_override(s, assignment, "Settings.set");
           })
      .def("validate", [](const geograsp::Settings& s) { geograsp::validate(s); })
      .def("to_json", [](const geograsp::Settings& s) { return geograsp::to_json(s).dump(); });

  m.def("read_cloud", [](const std::string& path) {
    geograsp::LoadedCloud in;
    {
      py::gil_scoped_release release;
      in = geograsp::read_cloud(path);
    }
    return cloud_dict(in);
  });
  // ROS 1 bags, read without ROS (lib/io/rosbag.cpp): the messages of a topic, then each as a cloud.
  m.def("scan_bag", [](const std::string& path, const std::string& topic, std::uint64_t every) {
    geograsp::BagContents bag;
    {
      py::gil_scoped_release release;
      bag = geograsp::scan_bag(path, topic, every);
    }
    py::list messages;
    for (const geograsp::BagMessage& m : bag.messages) {
      py::dict d;
      d["topic"] = m.topic, d["index"] = m.index, d["bag_sec"] = m.stamp_sec, d["bag_nsec"] = m.stamp_nsec;
      d["offset"] = m.offset, d["size"] = m.size;
      d["chunk"] = py::make_tuple(m.chunk.compression, m.chunk.offset, m.chunk.size, m.chunk.raw_size);
      messages.append(d);
    }
    py::dict out;
    out["messages"] = messages, out["topics"] = bag.topics, out["error"] = bag.error;
    return out;
  });
  m.def("read_bag_cloud", [](const std::string& path, const py::dict& d) {
    geograsp::BagMessage m;
    m.topic = d["topic"].cast<std::string>(), m.index = d["index"].cast<std::uint64_t>();
    m.offset = d["offset"].cast<std::uint64_t>(), m.size = d["size"].cast<std::uint32_t>();
    const auto chunk = d["chunk"].cast<std::tuple<std::string, std::uint64_t, std::uint32_t, std::uint32_t>>();
    m.chunk = {std::get<0>(chunk), std::get<1>(chunk), std::get<2>(chunk), std::get<3>(chunk)};
    geograsp::BagCloud c;
    {
      py::gil_scoped_release release;
      c = geograsp::read_bag_cloud(path, m);
    }
    py::dict out = cloud_dict(c.loaded);
    out["frame_id"] = c.frame_id, out["stamp_sec"] = c.stamp_sec, out["stamp_nsec"] = c.stamp_nsec;
    return out;
  });
  m.def("compute", &compute, py::arg("points"), py::arg("width"), py::arg("height"),
        py::arg("viewpoint"), py::arg("settings"), py::arg("name"), py::arg("format"), py::arg("fields"));
}
