// NumPy arrays out of the simulation's plain data: copies for small per-robot state, and
// read-only views for the maps, whose base object keeps their owner alive.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/strategy.hpp"

namespace covsim::python {

namespace py = pybind11;

/// A new C-ordered (rows, cols) float64 array, to be filled.
py::array_t<double> new_matrix(std::size_t rows, std::size_t cols);

/// (n, 3) [x, y, theta] of the poses.
py::array_t<double> poses_array(const std::vector<Pose>& poses);

/// (ny, nx) read-only view of a map's dense values (row-major, Grid::index); `owner` is the
/// array's base, kept alive as long as the view.
py::array map_view(const Grid& g, const float* values, py::handle owner);
/// Robot i's map Q_i: a view as map_view's when the simulation keeps its own maps `dense`; a
/// copy of a tiled one, which has no one array to view.
py::array own_map_array(const CoverageMap& m, bool dense, py::handle owner);
/// The same for the domain mask (uint8, 1 for cells of D).
py::array mask_view(const Grid& g, const std::uint8_t* mask, py::handle owner);

/// The grid as a dict: xmin, ymin, xmax, ymax, h, nx, ny and c_star.
py::dict grid_dict(const Grid& g, double c_star);

/// Ranges of one rear fan, NaN where a ray has no return, into row `row` of `out` (rows of
/// at least `rear.size()` values; the rest of the row stays NaN).
void fill_rear_ranges(const std::vector<RearReading>& rear, double* row);

/// What the rules after the controller did to the last command of the robots `ids` (rows in
/// that order), read from the step record as timeseries.csv reads it.
struct CutFlags {
  py::array_t<bool> safety_modified;  ///< (k,): the safety layer changed the command
  py::array_t<bool> deadlock;         ///< (k,): the deadlock rule steered the robot
  py::list cuts;                      ///< k str: timeseries.csv's `cuts`, '+'-joined
};
CutFlags cut_flags(const StepRecord& rec, const std::vector<std::size_t>& ids);

}  // namespace covsim::python
