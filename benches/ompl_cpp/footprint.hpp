// A convex polygon footprint checked conservatively against an occupancy grid (the car's).
//
// The grid's cells are closed squares; the map's outside counts as obstacle. A pose is
// free when the footprint inflated by a margin m (every edge pushed out by m, so the
// inflated polygon holds the footprint's m-neighbourhood) meets no occupied square and
// stays inside the map. The test is exact for that polygon: a convex polygon meets a
// closed square of row strip [y0, y1] exactly when its cut by the strip, an interval
// [xa, xb] of x, meets the square's [x0, x1] (a separating-axis test of the polygon
// against every occupied cell in its bounding box, done a row at a time on prefix sums).
//
// Along a motion, poses are sampled so that no footprint point moves more than 2m between
// samples: every point of the swept area then lies within m of the footprint at one of the
// two samples around it, inside an inflated footprint that was checked free.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace footprint {

struct Vec2 {
    double x = 0, y = 0;
};

// Occupied cells of a grid, rows counted from the bottom (y up), with 2-D prefix sums.
class Occupancy {
public:
    // `occupied(r, c)`, r counted from the top row (as in a PGM), for rows x cols cells of size `cell`.
    template <class F>
    Occupancy(int rows, int cols, double cell, double ox, double oy, F occupied)
        : rows_(rows), cols_(cols), cell_(cell), ox_(ox), oy_(oy),
          sum_(static_cast<size_t>(rows + 1) * (cols + 1), 0) {
        for (int w = 0; w < rows; ++w)
            for (int c = 0; c < cols; ++c)
                at(w + 1, c + 1) = (occupied(rows - 1 - w, c) ? 1 : 0) + at(w, c + 1) + at(w + 1, c) - at(w, c);
    }
    int rows() const { return rows_; }
    int cols() const { return cols_; }
    double cell() const { return cell_; }
    double ox() const { return ox_; }
    double oy() const { return oy_; }
    // Occupied cells in rows w0..w1 (from the bottom) and columns c0..c1, all inclusive and in range.
    long count(int w0, int w1, int c0, int c1) const {
        return at(w1 + 1, c1 + 1) - at(w0, c1 + 1) - at(w1 + 1, c0) + at(w0, c0);
    }

private:
    long &at(int w, int c) { return sum_[static_cast<size_t>(w) * (cols_ + 1) + c]; }
    long at(int w, int c) const { return sum_[static_cast<size_t>(w) * (cols_ + 1) + c]; }
    int rows_, cols_;
    double cell_, ox_, oy_;
    std::vector<long> sum_;
};

// The closed cells [first, last] that a closed interval [lo, hi] of one axis meets.
inline std::pair<int, int> cells_met(double lo, double hi, double origin, double cell) {
    return {static_cast<int>(std::ceil((lo - origin) / cell)) - 1, static_cast<int>(std::floor((hi - origin) / cell))};
}

class Polygon {
public:
    // `body`: a convex polygon in the body frame (either orientation); `margin` > 0.
    Polygon(std::vector<Vec2> body, double margin, const Occupancy &occ) : body_(std::move(body)), m_(margin), occ_(occ) {
        if (body_.size() < 3 || !(margin > 0)) throw std::invalid_argument("footprint: need 3+ vertices and a margin > 0");
        double area = 0;
        for (size_t i = 0; i < body_.size(); ++i) {
            const Vec2 &a = body_[i], &b = body_[(i + 1) % body_.size()];
            area += a.x * b.y - b.x * a.y;
        }
        if (area < 0) std::reverse(body_.begin(), body_.end());
        for (size_t i = 0; i < body_.size(); ++i) {  // the row cuts below assume a convex polygon
            const Vec2 &a = body_[i], &b = body_[(i + 1) % body_.size()], &c = body_[(i + 2) % body_.size()];
            if ((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x) < 0)
                throw std::invalid_argument("footprint: the polygon is not convex");
        }
        inflated_ = inflate(body_, margin);
    }
    double margin() const { return m_; }
    const std::vector<Vec2> &inflated() const { return inflated_; }

    // The fastest any footprint point moves while the reference point drives at (v, w):
    // a point b of the body moves at |(v - w b_y, w b_x)|, a convex function of b, so the
    // largest is at a vertex.
    double max_point_speed(double v, double w) const {
        double s = 0;
        for (const Vec2 &b : body_) s = std::max(s, std::hypot(v - w * b.y, w * b.x));
        return s;
    }

    // Samples a motion needs so that no footprint point moves more than 2m between two of them.
    int samples(double v, double w, double duration) const {
        double travel = max_point_speed(v, w) * duration;
        return std::max(1, static_cast<int>(std::ceil(travel / (2 * m_))));
    }

    // True when the inflated footprint at pose (x, y, th) meets no occupied cell and stays in the map.
    bool free_at(double x, double y, double th) const {
        const double c = std::cos(th), s = std::sin(th);
        Vec2 world[kMaxVertices];
        const size_t n = inflated_.size();
        double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
        for (size_t i = 0; i < n; ++i) {
            const Vec2 &b = inflated_[i];
            world[i] = {x + c * b.x - s * b.y, y + s * b.x + c * b.y};
            xmin = std::min(xmin, world[i].x), xmax = std::max(xmax, world[i].x);
            ymin = std::min(ymin, world[i].y), ymax = std::max(ymax, world[i].y);
        }
        if (!(std::isfinite(xmin) && std::isfinite(xmax) && std::isfinite(ymin) && std::isfinite(ymax))) return false;
        const double cell = occ_.cell();
        auto [w0, w1] = cells_met(ymin, ymax, occ_.oy(), cell);
        auto [c0, c1] = cells_met(xmin, xmax, occ_.ox(), cell);
        if (w0 < 0 || c0 < 0 || w1 >= occ_.rows() || c1 >= occ_.cols()) return false;  // reaches the outside
        if (occ_.count(w0, w1, c0, c1) == 0) return true;  // nothing in the bounding box
        for (int w = w0; w <= w1; ++w) {
            double xa, xb;
            const double y0 = occ_.oy() + w * cell;
            if (!strip_extent(world, n, y0, y0 + cell, xa, xb)) continue;
            auto [ca, cb] = cells_met(xa, xb, occ_.ox(), cell);
            ca = std::max(ca, c0), cb = std::min(cb, c1);
            if (ca <= cb && occ_.count(w, w, ca, cb) > 0) return false;
        }
        return true;
    }

private:
    static constexpr size_t kMaxVertices = 64;

    // Every edge of a counter-clockwise convex polygon pushed out by m (mitred corners).
    static std::vector<Vec2> inflate(const std::vector<Vec2> &p, double m) {
        if (p.size() > kMaxVertices) throw std::invalid_argument("footprint: too many vertices");
        const size_t n = p.size();
        std::vector<Vec2> normal(n), out(n);
        for (size_t i = 0; i < n; ++i) {  // outward unit normal of edge i -> i+1
            const Vec2 &a = p[i], &b = p[(i + 1) % n];
            double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
            if (!(len > 0)) throw std::invalid_argument("footprint: repeated vertex");
            normal[i] = {ey / len, -ex / len};
        }
        for (size_t i = 0; i < n; ++i) {
            const Vec2 &n1 = normal[(i + n - 1) % n], &n2 = normal[i];
            double k = m / (1 + n1.x * n2.x + n1.y * n2.y);  // convex: the normals are < pi apart
            out[i] = {p[i].x + k * (n1.x + n2.x), p[i].y + k * (n1.y + n2.y)};
        }
        return out;
    }

    // The x-extent [xa, xb] of the polygon's cut by the closed strip y in [y0, y1]; false if empty.
    static bool strip_extent(const Vec2 *p, size_t n, double y0, double y1, double &xa, double &xb) {
        xa = INFINITY, xb = -INFINITY;
        for (size_t i = 0; i < n; ++i) {
            const Vec2 &a = p[i], &b = p[(i + 1) % n];
            double lo = std::max(std::min(a.y, b.y), y0), hi = std::min(std::max(a.y, b.y), y1);
            if (lo > hi) continue;
            if (a.y == b.y) {
                xa = std::min({xa, a.x, b.x}), xb = std::max({xb, a.x, b.x});
                continue;
            }
            double slope = (b.x - a.x) / (b.y - a.y);
            double xl = a.x + (lo - a.y) * slope, xh = a.x + (hi - a.y) * slope;
            xa = std::min({xa, xl, xh}), xb = std::max({xb, xl, xh});
        }
        return xa <= xb;
    }

    std::vector<Vec2> body_, inflated_;
    double m_;
    const Occupancy &occ_;
};

}  // namespace footprint
