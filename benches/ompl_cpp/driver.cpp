// OMPL's control planners (KPIECE1, RRT, SST) on an mtrrt problem exported by export.py.
//
//   driver PROBLEM.txt --planner KPIECE1|RRT|SST --seed N [--time-limit S] [--runs K]
//          [--cell C] [--selection R] [--pruning R] [--min-steps 1] [--max-steps 10]
//          [--clock cpu|wall]
//
// Prints one line per run, `key=value` fields:
//   planner seed solved exact approximate time_s wall_s clock length cost final_length final_cost budget_s
//   checked states cell selection pruning status problem
// time_s (the solving thread's CPU time, or wall time with --clock wall; wall_s always wall),
// length and cost belong to the first exact solution; SST keeps optimising until the
// budget, final_length and final_cost are its best path's then. length = sum |v| dt along a path,
// re-propagated step by step; cost = the path's cost under SST's objective, the same travel
// (an odometer carried in the state).
//
// Model (the same as mtrrt's): state (x, y, theta, v, omega) in SE(2) x R^2, plus an odometer
// s (distance travelled, a third subspace of weight 0: no part of distances), control
// (a_v, a_omega) in [-a_v, a_v] x [-a_omega, a_omega]. One propagation step of dt sets
// v' = clamp(v + a_v dt, v_min, v_max), omega' = clamp(omega + a_omega dt, +-omega_max), then
// drives the exact arc of constant (v', omega') for dt. A control is held 1..10 steps.
//
// Validity: the disk centre against the occupancy grid (refined `subdivide` times) dilated by
// radius + h/2: a fine cell is blocked when any part of it is within that distance of an
// obstacle cell's square or of the outside of the map. Each step's arc is sampled every
// h = cell/2 of travel inside the propagator, so every point of the arc has clearance > radius
// (exact-conservative); a step that fails marks its end state invalid (v = NaN), which the
// validity checker rejects, so propagateWhileValid stops there.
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
};

std::vector<double> numbers(const std::map<std::string, std::string> &kv, const std::string &key, size_t n) {
    auto it = kv.find(key);
    if (it == kv.end()) fail("problem header lacks `" + key + "`");
    std::istringstream in(it->second);
    std::vector<double> out;
    std::string tok;
    while (in >> tok) out.push_back(tok == "none" ? kNone : std::stod(tok));
    if (out.size() != n) fail("`" + key + "` needs " + std::to_string(n) + " numbers, got: " + it->second);
    return out;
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

// ------------------------------------------------------------------ model

using SE2 = ob::SE2StateSpace::StateType;
using RV = ob::RealVectorStateSpace::StateType;

const SE2 &pose(const ob::State *s) { return *s->as<ob::CompoundState>()->as<SE2>(0); }
SE2 &pose(ob::State *s) { return *s->as<ob::CompoundState>()->as<SE2>(0); }
const RV &vel(const ob::State *s) { return *s->as<ob::CompoundState>()->as<RV>(1); }
RV &vel(ob::State *s) { return *s->as<ob::CompoundState>()->as<RV>(1); }
double odometer(const ob::State *s) { return (*s->as<ob::CompoundState>()->as<RV>(2))[0]; }
void set_odometer(ob::State *s, double v) { (*s->as<ob::CompoundState>()->as<RV>(2))[0] = v; }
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
        set_odometer(out, odometer(s) + std::abs(v) * duration);
    }
    bool canPropagateBackward() const override { return false; }

private:
    const Problem &p_;
    const Grid &g_;
    double h_;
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
        if (!std::isnan(p_.turn_tol)) excess = std::max(excess, std::abs(vel(s)[1]) - p_.turn_tol);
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
        double wt = std::isnan(p_.turn_tol) ? p_.omega_max : std::min(p_.turn_tol, p_.omega_max);
        vel(s)[0] = rng_.uniformReal(std::max(p_.v_min, -vt), std::min(p_.v_max, vt));
        vel(s)[1] = rng_.uniformReal(-wt, wt);
        set_odometer(s, 0.0);
    }
    unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

private:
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

// SST's objective: distance travelled, sum |v| dt, exact from the odometer (OMPL 1.5's SST
// costs a motion from its two end states only).
class Travel : public ob::OptimizationObjective {
public:
    explicit Travel(const ob::SpaceInformationPtr &si) : ob::OptimizationObjective(si) {
        description_ = "distance travelled";
    }
    ob::Cost stateCost(const ob::State *) const override { return identityCost(); }
    ob::Cost motionCost(const ob::State *a, const ob::State *b) const override {
        return ob::Cost(odometer(b) - odometer(a));
    }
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
    std::string problem, planner = "KPIECE1";
    unsigned long seed = 1;
    int runs = 1, min_steps = 1, max_steps = 10;
    double time_limit = 2.0, cell = 0, selection = 0, pruning = 0;
    bool wall_clock = false;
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
        else if (a == "--clock") {
            std::string c = next();
            if (c != "cpu" && c != "wall") fail("--clock must be cpu or wall");
            o.wall_clock = c == "wall";
        }
        else if (!a.empty() && a[0] == '-') fail("unknown option " + a);
        else o.problem = a;
    }
    if (o.problem.empty()) fail("usage: driver PROBLEM.txt --planner KPIECE1|RRT|SST --seed N [--time-limit S]");
    if (o.planner != "KPIECE1" && o.planner != "RRT" && o.planner != "SST") fail("unknown planner " + o.planner);
    return o;
}

// Re-propagate the path step by step: sum |v| dt, and check it reaches the goal validly.
double path_length(const oc::SpaceInformationPtr &si, const oc::PathControl &path, const Goal &goal, bool &ok) {
    double length = 0, step = si->getPropagationStepSize();
    ob::State *s = si->cloneState(path.getState(0));
    ob::State *t = si->allocState();
    ok = si->isValid(s);
    for (size_t i = 0; i < path.getControlCount(); ++i) {
        int steps = static_cast<int>(std::lround(path.getControlDuration(i) / step));
        for (int k = 0; k < steps; ++k) {
            si->getStatePropagator()->propagate(s, path.getControl(i), step, t);
            ok = ok && si->isValid(t);
            length += std::abs(vel(t)[0]) * step;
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

}  // namespace

int main(int argc, char **argv) {
    Options opt = parse(argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const Problem p = read_problem(opt.problem);
    const double step = p.v_max * p.dt;  // one full-speed step
    const double h = 0.5 * p.resolution / p.subdivide;  // travel between arc samples: half a fine cell
    const Grid grid = dilated_grid(p, p.radius + 0.5 * h);
    const double cell = opt.cell > 0 ? opt.cell : step;
    const double selection = opt.selection > 0 ? opt.selection : step;
    const double pruning = opt.pruning > 0 ? opt.pruning : 0.5 * step;

    ompl::RNG::setSeed(opt.seed);  // once per process, before any sampler exists
    for (int run = 0; run < opt.runs; ++run) {
        auto se2 = std::make_shared<ob::SE2StateSpace>();
        ob::RealVectorBounds b(2);
        b.setLow(0, p.ox);
        b.setLow(1, p.oy);
        b.setHigh(0, p.ox + grid.cols * grid.cell);
        b.setHigh(1, p.oy + grid.rows * grid.cell);
        se2->setBounds(b);
        se2->setSubspaceWeight(1, p.v_max / p.omega_max);  // a radian counts as a full-speed turn's travel
        auto vw = std::make_shared<ob::RealVectorStateSpace>(2);
        ob::RealVectorBounds vb(2);
        vb.setLow(0, p.v_min);
        vb.setHigh(0, p.v_max);
        vb.setLow(1, -p.omega_max);
        vb.setHigh(1, p.omega_max);
        vw->setBounds(vb);
        auto space = std::make_shared<ob::CompoundStateSpace>();
        space->addSubspace(se2, 1.0);
        space->addSubspace(vw, p.dt);  // a speed difference counts as one step's travel
        auto odo = std::make_shared<ob::RealVectorStateSpace>(1);
        odo->setBounds(0.0, kMaxOdometer);
        space->addSubspace(odo, 0.0);
        space->registerDefaultProjection(std::make_shared<XYProjection>(space.get(), cell));

        auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
        ob::RealVectorBounds cb(2);
        cb.setLow(0, -p.a_v);
        cb.setHigh(0, p.a_v);
        cb.setLow(1, -p.a_omega);
        cb.setHigh(1, p.a_omega);
        cspace->setBounds(cb);

        oc::SimpleSetup ss(cspace);
        oc::SpaceInformationPtr si = ss.getSpaceInformation();
        ss.setStateValidityChecker([&grid, si](const ob::State *s) {
            return std::isfinite(vel(s)[0]) && si->satisfiesBounds(s) && grid.free_at(pose(s).getX(), pose(s).getY());
        });
        ss.setStatePropagator(std::make_shared<Propagator>(si, p, grid, h));
        si->setPropagationStepSize(p.dt);
        si->setMinMaxControlDuration(opt.min_steps, opt.max_steps);
        si->setStateValidityCheckingResolution(0.2 * p.radius / space->getMaximumExtent());

        ob::ScopedState<> start(space);
        pose(start.get()).setXY(p.start[0], p.start[1]);
        pose(start.get()).setYaw(wrap(p.start[2]));
        vel(start.get())[0] = p.start[3];
        vel(start.get())[1] = p.start[4];
        set_odometer(start.get(), 0.0);
        ss.addStartState(start);
        auto goal = std::make_shared<Goal>(si, p);
        ss.setGoal(goal);
        auto objective = std::make_shared<Travel>(si);
        ss.setOptimizationObjective(objective);

        ob::PlannerPtr planner;
        if (opt.planner == "KPIECE1") planner = std::make_shared<oc::KPIECE1>(si);
        else if (opt.planner == "RRT") planner = std::make_shared<oc::RRT>(si);
        else {
            auto sst = std::make_shared<oc::SST>(si);
            sst->setSelectionRadius(selection);
            sst->setPruningRadius(pruning);
            planner = sst;
        }
        ss.setPlanner(planner);
        ss.setup();
        if (!si->isValid(start.get())) fail(p.name + ": the start state is invalid on the dilated grid");

        // Phase 1: until the first exact solution (SST: a cost threshold of infinity makes
        // its first solution "sufficiently short", so it returns then). Phase 2, SST only:
        // keep optimising for the rest of the budget.
        objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
        // The budget and the times are the solving thread's CPU time by default (the
        // machine may be shared; OMPL's control planners are single-threaded), checked
        // every millisecond from OMPL's terminator thread; `--clock wall` uses wall time.
        const Clock clock(opt.wall_clock);
        ob::PlannerStatus status = planner->solve(clock.budget(opt.time_limit));
        double first = clock.seconds(), first_wall = clock.wall_seconds();
        const auto pdef = ss.getProblemDefinition();
        bool exact = pdef->hasExactSolution();
        bool approximate = !exact && pdef->hasApproximateSolution();
        double final_cost = NAN, final_length = NAN;
        if (opt.planner == "SST" && exact) {
            objective->setCostThreshold(ob::Cost(0.0));
            if (first < opt.time_limit) planner->solve(clock.budget(opt.time_limit));
        }
        double length = NAN, cost = NAN;
        bool checked = false;
        if (exact) {
            // pdef keeps every exact path the planner added; SST adds one per solve() that
            // improved on the last, so the costliest is the first solution, the cheapest the final.
            const oc::PathControl *first_path = nullptr, *best_path = nullptr;
            double worst = -1, best = std::numeric_limits<double>::infinity();
            for (const auto &sol : pdef->getSolutions()) {
                if (sol.approximate_) continue;
                const auto *path = static_cast<const oc::PathControl *>(sol.path_.get());
                double c = path_cost(*objective, *path);
                if (c > worst) worst = c, first_path = path;
                if (c < best) best = c, best_path = path;
            }
            bool ok_first = false, ok_best = false;
            length = path_length(si, *first_path, *goal, ok_first);
            cost = worst;
            double best_length = path_length(si, *best_path, *goal, ok_best);
            checked = ok_first && ok_best;
            if (opt.planner == "SST") final_cost = best, final_length = best_length;
        }
        std::string status_text = status.asString();
        std::replace(status_text.begin(), status_text.end(), ' ', '_');
        ob::PlannerData pd(si);
        planner->getPlannerData(pd);
        std::printf(
            "planner=%s seed=%lu run=%d solved=%d exact=%d approximate=%d time_s=%.6f wall_s=%.6f clock=%s length=%.6g cost=%.6g "
            "final_length=%.6g final_cost=%.6g budget_s=%.3f checked=%d states=%u cell=%.6g selection=%.6g pruning=%.6g "
            "status=%s problem=%s\n",
            opt.planner.c_str(), opt.seed, run, exact ? 1 : 0, exact ? 1 : 0, approximate ? 1 : 0,
            first, first_wall, opt.wall_clock ? "wall" : "cpu", length, cost, final_length, final_cost, opt.time_limit, checked ? 1 : 0,
            pd.numVertices(), opt.planner == "KPIECE1" ? cell : NAN, opt.planner == "SST" ? selection : NAN,
            opt.planner == "SST" ? pruning : NAN, status_text.c_str(), p.name.c_str());
        std::fflush(stdout);
    }
    return 0;
}
