#include "arrays.hpp"

#include <algorithm>
#include <limits>

namespace covsim::python {

namespace {

template <class T>
py::array read_only_view(const Grid& g, const T* data, py::handle owner) {
  const auto ny = static_cast<py::ssize_t>(g.ny);
  const auto nx = static_cast<py::ssize_t>(g.nx);
  const auto item = static_cast<py::ssize_t>(sizeof(T));
  py::array a(py::dtype::of<T>(), {ny, nx}, {nx * item, item}, data, owner);
  // The simulation owns the values; a write from Python would bypass its incremental sums.
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

py::array_t<double> new_matrix(std::size_t rows, std::size_t cols) {
  return py::array_t<double>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
}

py::array_t<double> poses_array(const std::vector<Pose>& poses) {
  py::array_t<double> a = new_matrix(poses.size(), 3);
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    m(r, 0) = poses[i].x;
    m(r, 1) = poses[i].y;
    m(r, 2) = poses[i].theta;
  }
  return a;
}

py::array map_view(const Grid& g, const float* values, py::handle owner) {
  return read_only_view(g, values, owner);
}

py::array own_map_array(const CoverageMap& m, bool dense, py::handle owner) {
  if (dense) return map_view(m.grid(), m.values().data(), owner);
  const std::vector<float> q = m.to_dense();
  py::array_t<float> copy(
      {static_cast<py::ssize_t>(m.grid().ny), static_cast<py::ssize_t>(m.grid().nx)});
  std::copy(q.begin(), q.end(), copy.mutable_data());
  return std::move(copy);
}

py::array mask_view(const Grid& g, const std::uint8_t* mask, py::handle owner) {
  return read_only_view(g, mask, owner);
}

py::dict grid_dict(const Grid& g, double c_star) {
  py::dict d;
  d["xmin"] = g.xmin;
  d["ymin"] = g.ymin;
  d["xmax"] = g.xmin + g.nx * g.h;
  d["ymax"] = g.ymin + g.ny * g.h;
  d["cell_size"] = g.h;
  d["nx"] = g.nx;
  d["ny"] = g.ny;
  d["c_star"] = c_star;
  return d;
}

void fill_rear_ranges(const std::vector<RearReading>& rear, double* row) {
  for (std::size_t j = 0; j < rear.size(); ++j) {
    row[j] = rear[j].range ? *rear[j].range : std::numeric_limits<double>::quiet_NaN();
  }
}

CutFlags cut_flags(const StepRecord& rec, const std::vector<std::size_t>& ids) {
  CutFlags f{py::array_t<bool>(static_cast<py::ssize_t>(ids.size())),
             py::array_t<bool>(static_cast<py::ssize_t>(ids.size())), py::list()};
  bool* safety = f.safety_modified.mutable_data();
  bool* deadlock = f.deadlock.mutable_data();
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const RobotStep& r = rec.robots[ids[j]];
    safety[j] = r.safety_modified;
    deadlock[j] = r.deadlock;
    f.cuts.append(cut_labels(r));
  }
  return f;
}

}  // namespace covsim::python
