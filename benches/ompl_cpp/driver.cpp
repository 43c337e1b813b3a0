// OMPL's control planners (KPIECE1, RRT, SST) on an mtrrt problem exported by export.py, and
// for a car the geometric reference RS-RRTstar (RRT* on Reeds–Shepp curves, reeds_shepp.hpp).
//
//   driver PROBLEM.txt --planner KPIECE1|RRT|SST|RS-RRTstar --seed N [--time-limit S] [--runs K]
//          [--cell C] [--selection R] [--pruning R] [--min-steps 1] [--max-steps 10]
//          [--clock cpu|wall] [--objective length|duration] [--path FILE]
//
// Prints one line per run, `key=value` fields:
//   planner seed solved exact approximate time_s wall_s clock length cost final_length final_cost budget_s
//   checked states cell selection pruning status problem
// time_s (the solving thread's CPU time, or wall time with --clock wall; wall_s always wall),
// length and cost belong to the first exact solution; SST keeps optimising until the
// budget, final_length and final_cost are its best path's then. length = sum |v| dt along a path,
// re-propagated step by step; cost = the path's cost under SST's objective: with --objective
// length (the default) the same travel, with duration the time driven (an odometer of both
// carried in the state). --path FILE writes the first exact path re-propagated,
// one state a step: `x y theta v omega` (the car: `x y theta v omega phi`), for tests/checker.py.
//
// Two models (the same as mtrrt's), both with state (x, y, theta, v, u) in SE(2) x R^2 plus an
// odometer s (distance travelled, a third subspace of weight 0: no part of distances), a
// control (a_v, a_u) held 1..10 steps, and steps of dt that set v' = clamp(v + a_v dt,
// v_min, v_max), u' = clamp(u + a_u dt, +-u_max), then drive the exact arc of constant (v', omega').
//
// The unicycle (u = omega, omega' = u'): control in [-a_v, a_v] x [-a_omega, a_omega]. Validity:
// the disk centre against the occupancy grid (refined `subdivide` times) dilated by radius + h/2:
// a fine cell is blocked when any part of it is within that distance of an obstacle cell's square
// or of the outside of the map. Each step's arc is sampled every h = cell/2 of travel inside the
// propagator, so every point of the arc has clearance > radius (exact-conservative).
//
// The car (`model bicycle`: u = the steering angle phi, omega' = v' tan(phi') / wheelbase, reference
// point the rear axle): control in [-a_v, a_v] x [-steer_rate, steer_rate]. Validity: the footprint
// polygon inflated by m = half a fine cell against the grid's closed cell squares, the map's outside
// an obstacle (footprint.hpp); each step's arc is sampled so that no footprint point moves more than
// 2m between samples, so the swept area stays inside checked inflated footprints.
//
// Either way a step that fails marks its end state invalid (v = NaN), which the validity checker
// rejects, so propagateWhileValid stops there.
#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "footprint.hpp"
#include "reeds_shepp.hpp"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(const std::string &msg) {
    std::cerr << "driver: " << msg << "\n";
    std::exit(2);
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// ------------------------------------------------------------------ the exported problem

struct Problem {
    std::string name, grid_file;
    double resolution = 1, ox = 0, oy = 0;
    int subdivide = 1;
    double start[5] = {0, 0, 0, 0, 0};
    double gx = 0, gy = 0, goal_radius = 0;
    double goal_heading = kNone, heading_tol = kNone, speed_tol = kNone, turn_tol = kNone;
    double radius = 0, v_min = 0, v_max = 0, omega_max = 0, a_v = 0, a_omega = 0, dt = 0;
    bool bicycle = false;  // `model bicycle`: the car; its turn variable is the steering angle
    double wheelbase = 0, steer_max = 0, steer_rate = 0;
    std::vector<footprint::Vec2> footprint;  // the car's, body frame about the rear axle

    double turn_max() const { return bicycle ? steer_max : omega_max; }    // |omega| or |phi|
    double turn_accel() const { return bicycle ? steer_rate : a_omega; }   // its rate limit
    double omega(double v, double u) const { return bicycle ? v * std::tan(u) / wheelbase : u; }
};

// The numbers of `key` (`none` = NaN); n of them, or any count when n = 0.
std::vector<double> numbers(const std::map<std::string, std::string> &kv, const std::string &key, size_t n) {
    auto it = kv.find(key);
    if (it == kv.end()) fail("problem header lacks `" + key + "`");
    std::istringstream in(it->second);
    std::vector<double> out;
    std::string tok;
    while (in >> tok) out.push_back(tok == "none" ? kNone : std::stod(tok));
    if (n > 0 && out.size() != n) fail("`" + key + "` needs " + std::to_string(n) + " numbers, got: " + it->second);
    return out;
}

// The car's keys: `model bicycle`, its steering and its footprint polygon `x0 y0 x1 y1 ...`.
void read_bicycle(const std::map<std::string, std::string> &kv, Problem &p) {
    p.bicycle = true;
    p.wheelbase = numbers(kv, "wheelbase", 1)[0];
    p.steer_max = numbers(kv, "steer_max", 1)[0];
    p.steer_rate = numbers(kv, "steer_rate", 1)[0];
    auto f = numbers(kv, "footprint", 0);
    if (f.size() < 6 || f.size() % 2) fail("`footprint` needs x y pairs of 3 or more vertices");
    for (size_t i = 0; i < f.size(); i += 2) p.footprint.push_back({f[i], f[i + 1]});
    if (!(p.wheelbase > 0 && p.steer_max > 0 && p.steer_max < 1.5 && p.steer_rate > 0))
        fail("the car needs wheelbase > 0, 0 < steer_max < 1.5 and steer_rate > 0");
}

Problem read_problem(const std::string &path) {
    std::ifstream in(path);
    if (!in) fail("cannot read " + path);
    std::map<std::string, std::string> kv;
    std::string line;
    while (std::getline(in, line)) {
        auto sp = line.find(' ');
        if (sp != std::string::npos) kv[line.substr(0, sp)] = line.substr(sp + 1);
    }
    Problem p;
    p.name = kv["name"];
    std::string dir = path.substr(0, path.find_last_of('/') + 1);
    p.grid_file = dir + kv["grid"];
    p.resolution = numbers(kv, "resolution", 1)[0];
    auto o = numbers(kv, "origin", 2);
    p.ox = o[0];
    p.oy = o[1];
    p.subdivide = static_cast<int>(numbers(kv, "subdivide", 1)[0]);
    auto s = numbers(kv, "start", 5);
    std::copy(s.begin(), s.end(), p.start);
    auto g = numbers(kv, "goal", 2);
    p.gx = g[0];
    p.gy = g[1];
    p.goal_radius = numbers(kv, "goal_radius", 1)[0];
    p.goal_heading = numbers(kv, "goal_heading", 1)[0];
    p.heading_tol = numbers(kv, "goal_heading_tolerance", 1)[0];
    p.speed_tol = numbers(kv, "goal_speed_tolerance", 1)[0];
    p.turn_tol = numbers(kv, "goal_turn_rate_tolerance", 1)[0];
    p.radius = numbers(kv, "disk_radius", 1)[0];
    p.v_min = numbers(kv, "v_min", 1)[0];
    p.v_max = numbers(kv, "v_max", 1)[0];
    p.omega_max = numbers(kv, "omega_max", 1)[0];
    p.a_v = numbers(kv, "a_v", 1)[0];
    p.a_omega = numbers(kv, "a_omega", 1)[0];
    p.dt = numbers(kv, "dt", 1)[0];
    auto model = kv.find("model");
    if (model != kv.end() && model->second == "bicycle") read_bicycle(kv, p);
    else if (model != kv.end() && model->second != "unicycle") fail("unknown model " + model->second);
    return p;
}

// ------------------------------------------------------------------ the dilated grid

struct Grid {
    int rows = 0, cols = 0;
    double cell = 1, ox = 0, oy = 0;
    std::vector<unsigned char> blocked;  // 1 = the disk centre may not be here

    bool free_at(double x, double y) const {
        double u = (x - ox) / cell, w = (y - oy) / cell;
        if (!(u >= 0 && w >= 0 && u < cols && w < rows)) return false;  // also rejects NaN
        int c = static_cast<int>(u), r = rows - 1 - static_cast<int>(w);
        return !blocked[static_cast<size_t>(r) * cols + c];
    }
};

std::vector<unsigned char> read_pgm(const std::string &path, int &cols, int &rows) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("cannot read " + path);
    std::string magic;
    int maxval = 0;
    in >> magic >> cols >> rows >> maxval;
    in.get();
    if (magic != "P5" || maxval != 255 || cols <= 0 || rows <= 0) fail(path + ": need an 8-bit binary PGM");
    std::vector<unsigned char> px(static_cast<size_t>(cols) * rows);
    in.read(reinterpret_cast<char *>(px.data()), static_cast<std::streamsize>(px.size()));
    if (!in) fail(path + ": truncated");
    return px;
}

// Fine cells whose square comes within `reach` of an obstacle square or the map's outside.
Grid dilated_grid(const Problem &p, double reach) {
    int cols0, rows0;
    auto px = read_pgm(p.grid_file, cols0, rows0);
    const int k = p.subdivide;
    Grid g;
    g.rows = rows0 * k;
    g.cols = cols0 * k;
    g.cell = p.resolution / k;
    g.ox = p.ox;
    g.oy = p.oy;
    const int R = g.rows, C = g.cols;
    std::vector<unsigned char> occ(static_cast<size_t>(R) * C);
    for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) occ[static_cast<size_t>(r) * C + c] = px[static_cast<size_t>(r / k) * cols0 + c / k] < 128;
    // Offsets whose square-to-square gap is <= reach.
    const int n = static_cast<int>(std::floor(reach / g.cell)) + 1;
    std::vector<std::pair<int, int>> kernel;
    for (int dy = -n; dy <= n; ++dy)
        for (int dx = -n; dx <= n; ++dx) {
            double gx = std::max(std::abs(dx) - 1, 0) * g.cell, gy = std::max(std::abs(dy) - 1, 0) * g.cell;
            if (std::hypot(gx, gy) <= reach) kernel.emplace_back(dy, dx);
        }
    g.blocked = occ;
    auto at = [&](int r, int c) { return occ[static_cast<size_t>(r) * C + c]; };
    for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) {
            if (!at(r, c)) continue;
            // Interior obstacle cells add nothing their boundary neighbours do not.
            bool boundary = r == 0 || c == 0 || r == R - 1 || c == C - 1 || !at(r - 1, c) || !at(r + 1, c) ||
                            !at(r, c - 1) || !at(r, c + 1);
            if (!boundary) continue;
            for (auto [dy, dx] : kernel) {
                int rr = r + dy, cc = c + dx;
                if (rr >= 0 && rr < R && cc >= 0 && cc < C) g.blocked[static_cast<size_t>(rr) * C + cc] = 1;
            }
        }
    // The outside of the map: a cell whose square is within reach of the boundary.
    for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) {
            int edge = std::min(std::min(r, c), std::min(R - 1 - r, C - 1 - c));
            if (edge * g.cell <= reach) g.blocked[static_cast<size_t>(r) * C + c] = 1;
        }
    return g;
}

// The car's occupancy: the map's grid refined `subdivide` times, not dilated (footprint.hpp).
footprint::Occupancy car_occupancy(const Problem &p) {
    int cols0, rows0;
    auto px = read_pgm(p.grid_file, cols0, rows0);
    const int k = p.subdivide;
    return footprint::Occupancy(rows0 * k, cols0 * k, p.resolution / k, p.ox, p.oy, [&](int r, int c) {
        return px[static_cast<size_t>(r / k) * cols0 + c / k] < 128;
    });
}

// What the states are checked against: the unicycle's dilated grid or the car's footprint.
struct World {
    double h = 0;  // fine cell / 2: the unicycle's travel between arc samples, the car's margin m
    double width = 0, height = 0;  // the map's extent from its origin
    Grid grid;  // the unicycle's
    std::unique_ptr<footprint::Occupancy> occ;  // the car's
    std::unique_ptr<footprint::Polygon> car;

    explicit World(const Problem &p) : h(0.5 * p.resolution / p.subdivide) {
        if (p.bicycle) {
            occ = std::make_unique<footprint::Occupancy>(car_occupancy(p));
            car = std::make_unique<footprint::Polygon>(p.footprint, h, *occ);
            width = occ->cols() * occ->cell();
            height = occ->rows() * occ->cell();
        } else {
            grid = dilated_grid(p, p.radius + 0.5 * h);
            width = grid.cols * grid.cell;
            height = grid.rows * grid.cell;
        }
    }
    bool free_at(double x, double y, double th) const { return car ? car->free_at(x, y, th) : grid.free_at(x, y); }
};

// ------------------------------------------------------------------ model

using SE2 = ob::SE2StateSpace::StateType;
using RV = ob::RealVectorStateSpace::StateType;

const SE2 &pose(const ob::State *s) { return *s->as<ob::CompoundState>()->as<SE2>(0); }
SE2 &pose(ob::State *s) { return *s->as<ob::CompoundState>()->as<SE2>(0); }
const RV &vel(const ob::State *s) { return *s->as<ob::CompoundState>()->as<RV>(1); }
RV &vel(ob::State *s) { return *s->as<ob::CompoundState>()->as<RV>(1); }
// The odometer: [0] the distance travelled, [1] the time driven.
double odometer(const ob::State *s, int k = 0) { return (*s->as<ob::CompoundState>()->as<RV>(2))[k]; }
void set_odometer(ob::State *s, double distance, double time = 0.0) {
    auto &odo = *s->as<ob::CompoundState>()->as<RV>(2);
    odo[0] = distance;
    odo[1] = time;
}
constexpr double kMaxOdometer = 1e12;

// Exact unicycle arc under constant (v, w) for time t (chord form, stable for w -> 0).
void arc(double x, double y, double th, double v, double w, double t, double &nx, double &ny, double &nth) {
    double half = 0.5 * w * t;
    double sinc = std::abs(half) < 1e-9 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
    double chord = v * t * sinc, mid = th + half;
    nx = x + chord * std::cos(mid);
    ny = y + chord * std::sin(mid);
    nth = th + 2 * half;
}

class Propagator : public oc::StatePropagator {
public:
    Propagator(const oc::SpaceInformationPtr &si, const Problem &p, const Grid &g, double h)
        : oc::StatePropagator(si), p_(p), g_(g), h_(h) {}

    void propagate(const ob::State *s, const oc::Control *u, double duration, ob::State *out) const override {
        const double *a = u->as<oc::RealVectorControlSpace::ControlType>()->values;
        const SE2 &q = pose(s);
        double x = q.getX(), y = q.getY(), th = q.getYaw();
        double v = std::clamp(vel(s)[0] + a[0] * duration, p_.v_min, p_.v_max);
        double w = std::clamp(vel(s)[1] + a[1] * duration, -p_.omega_max, p_.omega_max);
        bool ok = std::isfinite(vel(s)[0]);
        int n = std::max(1, static_cast<int>(std::ceil(std::abs(v) * duration / h_)));
        double nx = x, ny = y, nth = th;
        for (int i = 1; i <= n && ok; ++i) {
            arc(x, y, th, v, w, duration * i / n, nx, ny, nth);
            ok = g_.free_at(nx, ny);
        }
        arc(x, y, th, v, w, duration, nx, ny, nth);
        SE2 &o = pose(out);
        o.setXY(nx, ny);
        o.setYaw(wrap(nth));
        vel(out)[0] = ok ? v : kNone;  // an invalid step: the validity checker rejects NaN
        vel(out)[1] = w;
        set_odometer(out, odometer(s) + std::abs(v) * duration, odometer(s, 1) + duration);
    }
    bool canPropagateBackward() const override { return false; }

private:
    const Problem &p_;
    const Grid &g_;
    double h_;
};

// The car's step: v' and phi' within their rates and limits, then the arc of (v', v' tan(phi') / L),
// sampled so that no footprint point moves more than 2m between two checked poses.
class CarPropagator : public oc::StatePropagator {
public:
    CarPropagator(const oc::SpaceInformationPtr &si, const Problem &p, const footprint::Polygon &car)
        : oc::StatePropagator(si), p_(p), car_(car) {}

    void propagate(const ob::State *s, const oc::Control *u, double duration, ob::State *out) const override {
        const double *a = u->as<oc::RealVectorControlSpace::ControlType>()->values;
        const SE2 &q = pose(s);
        double x = q.getX(), y = q.getY(), th = q.getYaw();
        double v = std::clamp(vel(s)[0] + a[0] * duration, p_.v_min, p_.v_max);
        double phi = std::clamp(vel(s)[1] + a[1] * duration, -p_.steer_max, p_.steer_max);
        double w = p_.omega(v, phi);
        bool ok = std::isfinite(vel(s)[0]);
        int n = car_.samples(v, w, duration);
        double nx = x, ny = y, nth = th;
        for (int i = 1; i <= n && ok; ++i) {
            arc(x, y, th, v, w, duration * i / n, nx, ny, nth);
            ok = car_.free_at(nx, ny, nth);
        }
        arc(x, y, th, v, w, duration, nx, ny, nth);
        SE2 &o = pose(out);
        o.setXY(nx, ny);
        o.setYaw(wrap(nth));
        vel(out)[0] = ok ? v : kNone;  // an invalid step: the validity checker rejects NaN
        vel(out)[1] = phi;
        set_odometer(out, odometer(s) + std::abs(v) * duration, odometer(s, 1) + duration);
    }
    bool canPropagateBackward() const override { return false; }

private:
    const Problem &p_;
    const footprint::Polygon &car_;
};

class Goal : public ob::GoalSampleableRegion {
public:
    Goal(const ob::SpaceInformationPtr &si, const Problem &p) : ob::GoalSampleableRegion(si), p_(p) {
        setThreshold(p.goal_radius);
    }
    // Position error inside the region; outside it, beyond the radius by the worst violation.
    double distanceGoal(const ob::State *s) const override {
        const SE2 &q = pose(s);
        double d = std::hypot(q.getX() - p_.gx, q.getY() - p_.gy);
        double excess = 0;
        if (!std::isnan(p_.goal_heading))
            excess = std::max(excess, std::abs(wrap(q.getYaw() - p_.goal_heading)) - p_.heading_tol);
        if (!std::isnan(p_.speed_tol)) excess = std::max(excess, std::abs(vel(s)[0]) - p_.speed_tol);
        if (!std::isnan(p_.turn_tol)) excess = std::max(excess, std::abs(p_.omega(vel(s)[0], vel(s)[1])) - p_.turn_tol);
        return excess > 0 ? std::max(d, p_.goal_radius) + excess + 1e-9 : d;
    }
    void sampleGoal(ob::State *s) const override {
        double a = rng_.uniformReal(-M_PI, M_PI), rr = p_.goal_radius * std::sqrt(rng_.uniform01());
        SE2 &q = pose(s);
        q.setXY(p_.gx + rr * std::cos(a), p_.gy + rr * std::sin(a));
        q.setYaw(std::isnan(p_.goal_heading)
                     ? rng_.uniformReal(-M_PI, M_PI)
                     : wrap(p_.goal_heading + rng_.uniformReal(-p_.heading_tol, p_.heading_tol)));
        double vt = std::isnan(p_.speed_tol) ? std::numeric_limits<double>::infinity() : p_.speed_tol;
        vel(s)[0] = rng_.uniformReal(std::max(p_.v_min, -vt), std::min(p_.v_max, vt));
        vel(s)[1] = rng_.uniformReal(-turn_bound(vel(s)[0]), turn_bound(vel(s)[0]));
        set_odometer(s, 0.0);
    }
    unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

private:
    // The largest |omega| (unicycle) or |phi| (car, at speed v) the goal admits.
    double turn_bound(double v) const {
        if (std::isnan(p_.turn_tol)) return p_.turn_max();
        if (!p_.bicycle) return std::min(p_.turn_tol, p_.omega_max);
        if (v == 0) return p_.steer_max;
        return std::min(p_.steer_max, std::atan(p_.turn_tol * p_.wheelbase / std::abs(v)));
    }
    const Problem &p_;
    mutable ompl::RNG rng_;
};

// KPIECE1's projection: (x, y), square cells of the given size.
class XYProjection : public ob::ProjectionEvaluator {
public:
    XYProjection(const ob::StateSpace *space, double cell) : ob::ProjectionEvaluator(space), cell_(cell) {}
    unsigned int getDimension() const override { return 2; }
    void defaultCellSizes() override { cellSizes_ = {cell_, cell_}; }
    void project(const ob::State *s, Eigen::Ref<Eigen::VectorXd> out) const override {
        out(0) = pose(s).getX();
        out(1) = pose(s).getY();
    }

private:
    double cell_;
};

// SST's objective: distance travelled, sum |v| dt, or time driven, sum dt, exact from the
// odometer (OMPL 1.5's SST costs a motion from its two end states only).
class Travel : public ob::OptimizationObjective {
public:
    Travel(const ob::SpaceInformationPtr &si, bool duration)
        : ob::OptimizationObjective(si), k_(duration ? 1 : 0) {
        description_ = duration ? "time driven" : "distance travelled";
    }
    ob::Cost stateCost(const ob::State *) const override { return identityCost(); }
    ob::Cost motionCost(const ob::State *a, const ob::State *b) const override {
        return ob::Cost(odometer(b, k_) - odometer(a, k_));
    }

private:
    int k_;
};

// Seconds since construction on the calling thread's CPU clock (or the wall clock).
class Clock {
public:
    explicit Clock(bool wall) : wall_(wall), wall0_(std::chrono::steady_clock::now()) {
        if (pthread_getcpuclockid(pthread_self(), &cpu_) != 0) fail("no thread CPU clock");
        cpu0_ = cpu_now();
    }
    double seconds() const { return wall_ ? wall_seconds() : cpu_now() - cpu0_; }
    double wall_seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    }
    // Terminates once seconds() reaches `limit` (measured from construction).
    ob::PlannerTerminationCondition budget(double limit) const {
        return ob::PlannerTerminationCondition([this, limit] { return seconds() >= limit; }, 0.001);
    }

private:
    double cpu_now() const {
        timespec ts{};
        clock_gettime(cpu_, &ts);
        return ts.tv_sec + 1e-9 * ts.tv_nsec;
    }
    bool wall_;
    clockid_t cpu_{};
    double cpu0_ = 0;
    std::chrono::steady_clock::time_point wall0_;
};

struct Options {
    std::string problem, planner = "KPIECE1", path_file;
    unsigned long seed = 1;
    int runs = 1, min_steps = 1, max_steps = 10;
    double time_limit = 2.0, cell = 0, selection = 0, pruning = 0;
    bool wall_clock = false, duration = false;
};

Options parse(int argc, char **argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) fail("missing value after " + a);
            return argv[++i];
        };
        if (a == "--planner") o.planner = next();
        else if (a == "--seed") o.seed = std::stoul(next());
        else if (a == "--runs") o.runs = std::stoi(next());
        else if (a == "--time-limit") o.time_limit = std::stod(next());
        else if (a == "--cell") o.cell = std::stod(next());
        else if (a == "--selection") o.selection = std::stod(next());
        else if (a == "--pruning") o.pruning = std::stod(next());
        else if (a == "--min-steps") o.min_steps = std::stoi(next());
        else if (a == "--max-steps") o.max_steps = std::stoi(next());
        else if (a == "--path") o.path_file = next();
        else if (a == "--objective") {
            std::string c = next();
            if (c != "length" && c != "duration") fail("--objective must be length or duration");
            o.duration = c == "duration";
        }
        else if (a == "--clock") {
            std::string c = next();
            if (c != "cpu" && c != "wall") fail("--clock must be cpu or wall");
            o.wall_clock = c == "wall";
        }
        else if (!a.empty() && a[0] == '-') fail("unknown option " + a);
        else o.problem = a;
    }
    if (o.problem.empty()) fail("usage: driver PROBLEM.txt --planner KPIECE1|RRT|SST --seed N [--time-limit S]");
    if (o.planner != "KPIECE1" && o.planner != "RRT" && o.planner != "SST" && o.planner != "RS-RRTstar")
        fail("unknown planner " + o.planner);
    return o;
}

// One line of a --path file: x y theta v omega (the car: and phi).
void write_state(std::FILE *out, const Problem &p, const ob::State *s) {
    const SE2 &q = pose(s);
    double v = vel(s)[0], u = vel(s)[1];
    std::fprintf(out, "%.17g %.17g %.17g %.17g %.17g", q.getX(), q.getY(), q.getYaw(), v, p.omega(v, u));
    if (p.bicycle) std::fprintf(out, " %.17g", u);
    std::fprintf(out, "\n");
}

// Re-propagate the path step by step: sum |v| dt, and check it reaches the goal validly;
// with `out`, write every state to it.
double path_length(const oc::SpaceInformationPtr &si, const oc::PathControl &path, const Goal &goal, bool &ok,
                   const Problem &p, std::FILE *out = nullptr) {
    double length = 0, step = si->getPropagationStepSize();
    ob::State *s = si->cloneState(path.getState(0));
    ob::State *t = si->allocState();
    ok = si->isValid(s);
    if (out) write_state(out, p, s);
    for (size_t i = 0; i < path.getControlCount(); ++i) {
        int steps = static_cast<int>(std::lround(path.getControlDuration(i) / step));
        for (int k = 0; k < steps; ++k) {
            si->getStatePropagator()->propagate(s, path.getControl(i), step, t);
            ok = ok && si->isValid(t);
            length += std::abs(vel(t)[0]) * step;
            if (out) write_state(out, p, t);
            std::swap(s, t);
        }
    }
    ok = ok && goal.isSatisfied(s);
    si->freeState(s);
    si->freeState(t);
    return length;
}

double path_cost(const ob::OptimizationObjective &objective, const oc::PathControl &path) {
    double c = 0;
    for (size_t i = 0; i + 1 < path.getStateCount(); ++i)
        c += objective.motionCost(path.getState(i), path.getState(i + 1)).value();
    return c;
}

// The state space SE(2) x (v, u) x odometer, with KPIECE1's projection on (x, y).
ob::StateSpacePtr make_space(const Problem &p, const World &world, double cell) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    b.setLow(0, p.ox);
    b.setLow(1, p.oy);
    b.setHigh(0, p.ox + world.width);
    b.setHigh(1, p.oy + world.height);
    se2->setBounds(b);
    // A radian of heading counts as the unicycle's full-speed turn's travel through it, or
    // as the car's travel through it at full lock (its minimum turning radius).
    se2->setSubspaceWeight(1, p.bicycle ? p.wheelbase / std::tan(p.steer_max) : p.v_max / p.omega_max);
    auto vw = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds vb(2);
    vb.setLow(0, p.v_min);
    vb.setHigh(0, p.v_max);
    vb.setLow(1, -p.turn_max());
    vb.setHigh(1, p.turn_max());
    vw->setBounds(vb);
    auto space = std::make_shared<ob::CompoundStateSpace>();
    space->addSubspace(se2, 1.0);
    space->addSubspace(vw, p.dt);  // a speed difference counts as one step's travel
    auto odo = std::make_shared<ob::RealVectorStateSpace>(2);
    odo->setBounds(0.0, kMaxOdometer);
    space->addSubspace(odo, 0.0);
    space->registerDefaultProjection(std::make_shared<XYProjection>(space.get(), cell));
    return space;
}

// Controls (a_v, a_u) in [-a_v, a_v] x [-a_omega, a_omega] (unicycle) or x [-steer_rate, steer_rate] (car).
oc::ControlSpacePtr make_controls(const ob::StateSpacePtr &space, const Problem &p) {
    auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
    ob::RealVectorBounds cb(2);
    cb.setLow(0, -p.a_v);
    cb.setHigh(0, p.a_v);
    cb.setLow(1, -p.turn_accel());
    cb.setHigh(1, p.turn_accel());
    cspace->setBounds(cb);
    return cspace;
}

ob::PlannerPtr make_planner(const Options &opt, const oc::SpaceInformationPtr &si, double selection, double pruning) {
    if (opt.planner == "KPIECE1") return std::make_shared<oc::KPIECE1>(si);
    if (opt.planner == "RRT") return std::make_shared<oc::RRT>(si);
    auto sst = std::make_shared<oc::SST>(si);
    sst->setSelectionRadius(selection);
    sst->setPruningRadius(pruning);
    return sst;
}

struct Radii {
    double cell, selection, pruning;  // KPIECE1's projection cell, SST's radii
};

// One run's set-up: the space, validity, propagator, start, goal, objective and planner.
struct Run {
    std::unique_ptr<oc::SimpleSetup> ss;
    std::shared_ptr<Goal> goal;
    std::shared_ptr<Travel> objective;
    ob::PlannerPtr planner;
};

Run make_run(const Options &opt, const Problem &p, const World &world, const Radii &radii) {
    auto space = make_space(p, world, radii.cell);
    Run run;
    run.ss = std::make_unique<oc::SimpleSetup>(make_controls(space, p));
    oc::SimpleSetup &ss = *run.ss;
    oc::SpaceInformationPtr si = ss.getSpaceInformation();
    ss.setStateValidityChecker([&world, si](const ob::State *s) {
        const SE2 &q = pose(s);
        return std::isfinite(vel(s)[0]) && si->satisfiesBounds(s) && world.free_at(q.getX(), q.getY(), q.getYaw());
    });
    if (p.bicycle) ss.setStatePropagator(std::make_shared<CarPropagator>(si, p, *world.car));
    else ss.setStatePropagator(std::make_shared<Propagator>(si, p, world.grid, world.h));
    si->setPropagationStepSize(p.dt);
    si->setMinMaxControlDuration(opt.min_steps, opt.max_steps);
    // For checkMotion (the control planners propagate and check steps themselves).
    si->setStateValidityCheckingResolution((p.bicycle ? 2 * world.h : 0.2 * p.radius) / space->getMaximumExtent());

    ob::ScopedState<> start(space);
    pose(start.get()).setXY(p.start[0], p.start[1]);
    pose(start.get()).setYaw(wrap(p.start[2]));
    vel(start.get())[0] = p.start[3];
    vel(start.get())[1] = p.start[4];
    set_odometer(start.get(), 0.0);
    ss.addStartState(start);
    run.goal = std::make_shared<Goal>(si, p);
    ss.setGoal(run.goal);
    run.objective = std::make_shared<Travel>(si, opt.duration);
    ss.setOptimizationObjective(run.objective);
    run.planner = make_planner(opt, si, radii.selection, radii.pruning);
    ss.setPlanner(run.planner);
    ss.setup();
    if (!si->isValid(start.get()))
        fail(p.name + (p.bicycle ? ": the start state collides (the footprint inflated by half a fine cell)"
                                 : ": the start state is invalid on the dilated grid"));
    return run;
}

// The first and the best exact path of a solved run, re-propagated and checked.
struct Paths {
    double length = NAN, cost = NAN, final_length = NAN, final_cost = NAN;
    bool checked = false;
};

Paths check_paths(const Options &opt, const Problem &p, const Run &run) {
    // pdef keeps every exact path the planner added; SST adds one per solve() that
    // improved on the last, so the costliest is the first solution, the cheapest the final.
    const oc::PathControl *first_path = nullptr, *best_path = nullptr;
    double worst = -1, best = std::numeric_limits<double>::infinity();
    for (const auto &sol : run.ss->getProblemDefinition()->getSolutions()) {
        if (sol.approximate_) continue;
        const auto *path = static_cast<const oc::PathControl *>(sol.path_.get());
        double c = path_cost(*run.objective, *path);
        if (c > worst) worst = c, first_path = path;
        if (c < best) best = c, best_path = path;
    }
    Paths out;
    bool ok_first = false, ok_best = false;
    const auto si = run.ss->getSpaceInformation();
    std::FILE *dump = opt.path_file.empty() ? nullptr : std::fopen(opt.path_file.c_str(), "w");
    if (!opt.path_file.empty() && !dump) fail("cannot write " + opt.path_file);
    out.length = path_length(si, *first_path, *run.goal, ok_first, p, dump);
    if (dump) std::fclose(dump);
    out.cost = worst;
    double best_length = path_length(si, *best_path, *run.goal, ok_best, p);
    out.checked = ok_first && ok_best;
    if (opt.planner == "SST") out.final_cost = best, out.final_length = best_length;
    return out;
}

// Solve (until the first exact solution; SST then keeps optimising), check, print one line.
void solve_and_report(const Options &opt, const Problem &p, const Run &run, const Radii &radii, int index) {
    // Phase 1: until the first exact solution (SST: a cost threshold of infinity makes
    // its first solution "sufficiently short", so it returns then). Phase 2, SST only:
    // keep optimising for the rest of the budget.
    run.objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    // The budget and the times are the solving thread's CPU time by default (the
    // machine may be shared; OMPL's control planners are single-threaded), checked
    // every millisecond from OMPL's terminator thread; `--clock wall` uses wall time.
    const Clock clock(opt.wall_clock);
    ob::PlannerStatus status = run.planner->solve(clock.budget(opt.time_limit));
    double first = clock.seconds(), first_wall = clock.wall_seconds();
    const auto pdef = run.ss->getProblemDefinition();
    bool exact = pdef->hasExactSolution();
    bool approximate = !exact && pdef->hasApproximateSolution();
    if (opt.planner == "SST" && exact) {
        run.objective->setCostThreshold(ob::Cost(0.0));
        if (first < opt.time_limit) run.planner->solve(clock.budget(opt.time_limit));
    }
    Paths paths = exact ? check_paths(opt, p, run) : Paths{};
    std::string status_text = status.asString();
    std::replace(status_text.begin(), status_text.end(), ' ', '_');
    ob::PlannerData pd(run.ss->getSpaceInformation());
    run.planner->getPlannerData(pd);
    std::printf(
        "planner=%s seed=%lu run=%d solved=%d exact=%d approximate=%d time_s=%.6f wall_s=%.6f clock=%s length=%.6g cost=%.6g "
        "final_length=%.6g final_cost=%.6g budget_s=%.3f checked=%d states=%u cell=%.6g selection=%.6g pruning=%.6g "
        "objective=%s status=%s problem=%s\n",
        opt.planner.c_str(), opt.seed, index, exact ? 1 : 0, exact ? 1 : 0, approximate ? 1 : 0, first, first_wall,
        opt.wall_clock ? "wall" : "cpu", paths.length, paths.cost, paths.final_length, paths.final_cost, opt.time_limit,
        paths.checked ? 1 : 0, pd.numVertices(), opt.planner == "KPIECE1" ? radii.cell : NAN,
        opt.planner == "SST" ? radii.selection : NAN, opt.planner == "SST" ? radii.pruning : NAN,
        opt.duration ? "duration" : "length", status_text.c_str(), p.name.c_str());
    std::fflush(stdout);
}

// The car's geometric reference (reeds_shepp.hpp): RRT* on Reeds–Shepp curves, one line.
void reeds_shepp_report(const Options &opt, const Problem &p, const World &world, int index) {
    if (!p.bicycle) fail("--planner RS-RRTstar needs a car (`model bicycle`)");
    const double rho = p.wheelbase / std::tan(p.steer_max);
    reeds_shepp::Query q{p.ox, p.oy, p.ox + world.width, p.oy + world.height, rho, {p.start[0], p.start[1], p.start[2]},
                         p.gx, p.gy, p.goal_radius, p.goal_heading, p.heading_tol};
    // Reference travel between checked poses: no footprint point moves more than 2m (a point's
    // speed per unit of reference travel is largest at full lock, either way).
    const footprint::Polygon &car = *world.car;
    const double step = 2 * car.margin() / std::max(car.max_point_speed(1, 1 / rho), car.max_point_speed(1, -1 / rho));
    const Clock clock(opt.wall_clock);
    auto r = reeds_shepp::plan(
        q, car, step, [&] { return clock.budget(opt.time_limit); }, [&clock] { return clock.seconds(); });
    std::printf(
        "planner=RS-RRTstar seed=%lu run=%d solved=%d exact=%d approximate=0 time_s=%.6f wall_s=%.6f clock=%s length=%.6g "
        "cost=%.6g final_length=%.6g final_cost=%.6g budget_s=%.3f checked=%d states=0 cell=nan selection=nan pruning=nan "
        "status=%s problem=%s\n",
        opt.seed, index, r.solved ? 1 : 0, r.solved ? 1 : 0, r.solved ? r.first_time : clock.seconds(), clock.wall_seconds(),
        opt.wall_clock ? "wall" : "cpu", r.first_length, r.first_length, r.final_length, r.final_length, opt.time_limit,
        r.solved ? 1 : 0, r.solved ? "Exact_solution" : "Timeout", p.name.c_str());
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char **argv) {
    Options opt = parse(argc, argv);
    ompl::msg::setLogLevel(std::getenv("OMPL_LOG") ? ompl::msg::LOG_DEBUG : ompl::msg::LOG_NONE);
    const Problem p = read_problem(opt.problem);
    const World world(p);
    const double step = p.v_max * p.dt;  // one full-speed step
    const Radii radii{opt.cell > 0 ? opt.cell : step, opt.selection > 0 ? opt.selection : step,
                      opt.pruning > 0 ? opt.pruning : 0.5 * step};
    ompl::RNG::setSeed(opt.seed);  // once per process, before any sampler exists
    for (int index = 0; index < opt.runs; ++index) {
        if (opt.planner == "RS-RRTstar") {
            reeds_shepp_report(opt, p, world, index);
            continue;
        }
        Run run = make_run(opt, p, world, radii);
        solve_and_report(opt, p, run, radii, index);
    }
    return 0;
}
