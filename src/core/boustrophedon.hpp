// The boustrophedon cellular decomposition (H. Choset, "Coverage of known spaces: the
// boustrophedon cellular decomposition", Autonomous Robots 9, 2000) of a rectangle less a set
// of discs (obstacles inflated by the clearance the robots keep), and the lanes that cover
// each cell. A slice x = const sweeps D from xmin to xmax; the free part of the slice is a set
// of intervals, and a cell ends wherever their connectivity changes: at a disc's leftmost and
// rightmost points (Choset's critical points) and where an interval closes between two discs
// or a disc and D's edge. Within a cell each slice meets it in one interval, so lanes along
// the slice cover it and end at its floor and ceiling, which are D's edges or the discs' arcs.
// Pure geometry, in the sweep's own frame.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "covsim/core/geometry.hpp"

namespace covsim {

/// A cell's floor or ceiling over one piece: D's edge y = edge, or an arc of disc `disc`.
struct CellBound {
  int disc = -1;       ///< -1: D's edge
  bool upper = false;  ///< the disc's upper arc (else its lower one)
  double edge = 0.0;   ///< y of D's edge, m, when disc is -1
};

/// A stretch [x0, x1) of a cell over which its floor and ceiling are each one curve.
struct CellPiece {
  double x0 = 0.0;
  double x1 = 0.0;
  CellBound floor, ceiling;
};

/// A cell: its pieces in increasing x, each starting where the previous one ends.
struct Cell {
  std::vector<CellPiece> pieces;
  double x0() const { return pieces.front().x0; }
  double x1() const { return pieces.back().x1; }
};

struct Decomposition {
  std::vector<Cell> cells;  ///< in increasing x0, then increasing y
  /// For each cell, the cells it meets across a critical slice, increasing.
  std::vector<std::vector<std::size_t>> adjacent;
};

/// The cells of D less the discs (discs may overlap each other and D's edges).
Decomposition decompose(const Domain& d, const std::vector<Disc>& discs);

/// The bound's y at x, m (x within the piece it bounds).
double bound_y(const CellBound& b, const std::vector<Disc>& discs, double x);
/// The cell's area, m^2 (exact: the arcs are integrated in closed form).
double cell_area(const Cell& c, const std::vector<Disc>& discs);
/// Whether p lies in the cell: x in a piece's [x0, x1), y in [floor, ceiling) (half-open, so
/// that a point on a shared boundary belongs to one cell only).
bool cell_contains(const Cell& c, const std::vector<Disc>& discs, const Eigen::Vector2d& p);

/// The cells in the preorder of a depth-first walk of the adjacency graph from `first`,
/// neighbours taken in increasing index (Choset's order of cells); cells the walk cannot reach
/// follow, each starting a walk of its own.
std::vector<std::size_t> depth_first_order(const Decomposition& dec, std::size_t first = 0);

/// The segment x = const from y0 up to y1, m.
struct Lane {
  double x = 0.0;
  double y0 = 0.0;
  double y1 = 0.0;
};

/// The lanes of a cell: the fewest evenly spaced ones (spacing at most `spacing`, the outer
/// ones half a spacing inside the cell's ends) that leave no point of it farther than spacing
/// / 2 across from one. They end on the discs' arcs, and `wall` (m) inside D's edges, where a
/// robot's body must stay clear; lanes outside [xmin + wall, xmax - wall] move onto that bound
/// or, off the cell, are dropped (the neighbour cell's lanes cover the strip).
std::vector<Lane> cell_lanes(const Cell& c, const std::vector<Disc>& discs, const Domain& d,
                             double spacing, double wall);

}  // namespace covsim
