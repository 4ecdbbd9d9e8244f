#include "covsim/core/boustrophedon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace covsim {

namespace {

// Events closer than this are one slice, m; intervals must overlap by more to connect.
constexpr double kEps = 1e-9;

// The half-height of disc c's chord at x (0 outside it).
double half_chord(const Disc& c, double x) {
  const double u = x - c.centre.x();
  return std::sqrt(std::max(0.0, c.radius * c.radius - u * u));
}

// A free interval of the slice, with the curves that bound it.
struct Interval {
  CellBound floor, ceiling;
};

// The free intervals of the slice at x, bottom to top.
std::vector<Interval> free_intervals(const Domain& d, const std::vector<Disc>& discs, double x) {
  struct Block {
    double lo, hi;
    int lo_disc, hi_disc;
  };
  std::vector<Block> blocks;
  for (std::size_t k = 0; k < discs.size(); ++k) {
    const double h = half_chord(discs[k], x);
    if (!(h > 0.0)) continue;
    const int id = static_cast<int>(k);
    blocks.push_back({discs[k].centre.y() - h, discs[k].centre.y() + h, id, id});
  }
  std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) {
    return a.lo < b.lo || (a.lo == b.lo && a.lo_disc < b.lo_disc);
  });
  std::vector<Block> merged;
  for (const Block& b : blocks) {
    if (!merged.empty() && b.lo <= merged.back().hi) {
      if (b.hi > merged.back().hi) {
        merged.back().hi = b.hi;
        merged.back().hi_disc = b.hi_disc;
      }
    } else {
      merged.push_back(b);
    }
  }
  std::vector<Interval> out;
  CellBound below{-1, false, d.ymin};
  double y = d.ymin;
  for (const Block& b : merged) {
    if (b.hi <= y) continue;
    if (b.lo >= d.ymax) break;
    if (b.lo > y) out.push_back({below, {b.lo_disc, false, 0.0}});
    y = b.hi;
    below = {b.hi_disc, true, 0.0};
    if (y >= d.ymax) return out;
  }
  out.push_back({below, {-1, false, d.ymax}});
  return out;
}

// Every x where the slice's intervals may change their bounding curves: D's ends, the discs'
// extreme points, where two discs' circles cross and where a circle crosses y = ymin or ymax.
std::vector<double> events(const Domain& d, const std::vector<Disc>& discs) {
  std::vector<double> xs = {d.xmin, d.xmax};
  for (std::size_t a = 0; a < discs.size(); ++a) {
    const Disc& c = discs[a];
    xs.push_back(c.centre.x() - c.radius);
    xs.push_back(c.centre.x() + c.radius);
    for (const double edge : {d.ymin, d.ymax}) {
      const double dy = edge - c.centre.y();
      if (std::abs(dy) < c.radius) {
        const double h = std::sqrt(c.radius * c.radius - dy * dy);
        xs.push_back(c.centre.x() - h);
        xs.push_back(c.centre.x() + h);
      }
    }
    for (std::size_t b = a + 1; b < discs.size(); ++b) {
      const Disc& e = discs[b];
      const Eigen::Vector2d v = e.centre - c.centre;
      const double dist = v.norm();
      if (!(dist > 0.0) || dist >= c.radius + e.radius || dist <= std::abs(c.radius - e.radius))
        continue;
      const double along = (dist * dist + c.radius * c.radius - e.radius * e.radius) / (2 * dist);
      const double h = std::sqrt(std::max(0.0, c.radius * c.radius - along * along));
      const Eigen::Vector2d mid = c.centre + along / dist * v;
      const Eigen::Vector2d n(-v.y() / dist, v.x() / dist);
      xs.push_back(mid.x() + h * n.x());
      xs.push_back(mid.x() - h * n.x());
    }
  }
  std::vector<double> kept;
  for (const double x : xs)
    if (x >= d.xmin && x <= d.xmax) kept.push_back(x);
  std::sort(kept.begin(), kept.end());
  std::vector<double> out;
  for (const double x : kept)
    if (out.empty() || x - out.back() > kEps) out.push_back(x);
  return out;
}

bool same(const CellBound& a, const CellBound& b) {
  return a.disc == b.disc && (a.disc < 0 ? a.edge == b.edge : a.upper == b.upper);
}

// The antiderivative of sqrt(r^2 - u^2), u clamped to [-r, r].
double arc_integral(double r, double u) {
  u = std::clamp(u, -r, r);
  return 0.5 * (u * std::sqrt(std::max(0.0, r * r - u * u)) + r * r * std::asin(u / r));
}

// The integral of the bound's y over [x0, x1].
double bound_integral(const CellBound& b, const std::vector<Disc>& discs, double x0, double x1) {
  if (b.disc < 0) return b.edge * (x1 - x0);
  const Disc& c = discs[static_cast<std::size_t>(b.disc)];
  const double arc =
      arc_integral(c.radius, x1 - c.centre.x()) - arc_integral(c.radius, x0 - c.centre.x());
  return c.centre.y() * (x1 - x0) + (b.upper ? arc : -arc);
}

}  // namespace

double bound_y(const CellBound& b, const std::vector<Disc>& discs, double x) {
  if (b.disc < 0) return b.edge;
  const Disc& c = discs[static_cast<std::size_t>(b.disc)];
  const double h = half_chord(c, x);
  return c.centre.y() + (b.upper ? h : -h);
}

Decomposition decompose(const Domain& d, const std::vector<Disc>& discs) {
  if (!(d.xmax > d.xmin && d.ymax > d.ymin))
    throw std::invalid_argument("boustrophedon: the domain is empty");
  for (std::size_t k = 0; k < discs.size(); ++k)
    if (!(discs[k].radius > 0.0))
      throw std::invalid_argument("boustrophedon: disc " + std::to_string(k) + " has radius " +
                                  std::to_string(discs[k].radius) + " m");
  const std::vector<double> xs = events(d, discs);
  Decomposition dec;
  // The intervals of the previous span, with the cell each one belongs to.
  std::vector<Interval> prev;
  std::vector<std::size_t> prev_cell;
  for (std::size_t j = 0; j + 1 < xs.size(); ++j) {
    const double x0 = xs[j], x1 = xs[j + 1];
    const std::vector<Interval> cur = free_intervals(d, discs, 0.5 * (x0 + x1));
    std::vector<std::size_t> cur_cell(cur.size());
    // Which of the previous span's intervals each of these meets across the slice x = x0.
    std::vector<std::vector<std::size_t>> preds(cur.size());
    std::vector<int> succ_count(prev.size(), 0);
    for (std::size_t b = 0; b < cur.size(); ++b) {
      const double lo = bound_y(cur[b].floor, discs, x0), hi = bound_y(cur[b].ceiling, discs, x0);
      for (std::size_t a = 0; a < prev.size(); ++a) {
        const double plo = bound_y(prev[a].floor, discs, x0);
        const double phi = bound_y(prev[a].ceiling, discs, x0);
        if (std::min(hi, phi) - std::max(lo, plo) > kEps) {
          preds[b].push_back(a);
          ++succ_count[a];
        }
      }
    }
    for (std::size_t b = 0; b < cur.size(); ++b) {
      const CellPiece piece{x0, x1, cur[b].floor, cur[b].ceiling};
      if (preds[b].size() == 1 && succ_count[preds[b][0]] == 1) {
        cur_cell[b] = prev_cell[preds[b][0]];
        std::vector<CellPiece>& pieces = dec.cells[cur_cell[b]].pieces;
        if (same(pieces.back().floor, piece.floor) && same(pieces.back().ceiling, piece.ceiling))
          pieces.back().x1 = x1;  // an event of some other curve: the same piece goes on
        else
          pieces.push_back(piece);
        continue;
      }
      // The connectivity changes here: a new cell, next to every cell it meets.
      cur_cell[b] = dec.cells.size();
      dec.cells.push_back({{piece}});
      dec.adjacent.emplace_back();
      for (const std::size_t a : preds[b]) {
        dec.adjacent[prev_cell[a]].push_back(cur_cell[b]);
        dec.adjacent[cur_cell[b]].push_back(prev_cell[a]);
      }
    }
    prev = cur;
    prev_cell = cur_cell;
  }
  for (auto& a : dec.adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return dec;
}

double cell_area(const Cell& c, const std::vector<Disc>& discs) {
  double a = 0.0;
  for (const CellPiece& p : c.pieces)
    a += bound_integral(p.ceiling, discs, p.x0, p.x1) - bound_integral(p.floor, discs, p.x0, p.x1);
  return a;
}

bool cell_contains(const Cell& c, const std::vector<Disc>& discs, const Eigen::Vector2d& p) {
  for (const CellPiece& piece : c.pieces) {
    if (p.x() < piece.x0 || p.x() >= piece.x1) continue;
    return p.y() >= bound_y(piece.floor, discs, p.x()) &&
           p.y() < bound_y(piece.ceiling, discs, p.x());
  }
  return false;
}

std::vector<std::size_t> depth_first_order(const Decomposition& dec, std::size_t first) {
  const std::size_t n = dec.cells.size();
  std::vector<std::size_t> order;
  std::vector<bool> seen(n, false);
  std::vector<std::size_t> stack;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t root = (first + k) % n;
    if (seen[root]) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      if (seen[c]) continue;
      seen[c] = true;
      order.push_back(c);
      // Pushed in reverse, so the lowest-indexed neighbour is walked first.
      for (auto it = dec.adjacent[c].rbegin(); it != dec.adjacent[c].rend(); ++it)
        if (!seen[*it]) stack.push_back(*it);
    }
  }
  return order;
}

std::vector<Lane> cell_lanes(const Cell& c, const std::vector<Disc>& discs, const Domain& d,
                             double spacing, double wall) {
  if (!(spacing > 0.0))
    throw std::invalid_argument("boustrophedon: lane spacing " + std::to_string(spacing) + " m");
  const double a = c.x0(), b = c.x1();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / spacing - kEps)));
  std::vector<Lane> lanes;
  for (int k = 0; k < n; ++k) {
    double x = a + (k + 0.5) * (b - a) / n;
    x = std::clamp(x, d.xmin + wall, d.xmax - wall);
    const auto piece = std::find_if(c.pieces.begin(), c.pieces.end(),
                                    [&](const CellPiece& p) { return x >= p.x0 && x <= p.x1; });
    if (piece == c.pieces.end()) continue;
    const double y0 =
        piece->floor.disc < 0 ? piece->floor.edge + wall : bound_y(piece->floor, discs, x);
    const double y1 =
        piece->ceiling.disc < 0 ? piece->ceiling.edge - wall : bound_y(piece->ceiling, discs, x);
    // A disc that reaches past D's edge leaves its arc outside the wall's bound there.
    const double lo = std::max(y0, d.ymin + wall), hi = std::min(y1, d.ymax - wall);
    if (hi > lo) lanes.push_back({x, lo, hi});
  }
  return lanes;
}

}  // namespace covsim
