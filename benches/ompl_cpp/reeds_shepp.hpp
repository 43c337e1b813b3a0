// The car's geometric reference: OMPL's Reeds–Shepp state space (forward and reverse arcs
// of the minimum turning radius and straight lines) with geometric RRT*, against the same
// conservative footprint check as the control planners (footprint.hpp). No speed and no
// steering rate: its best path's length is what any car path, whatever its dynamics, can
// at best approach, so it bounds the length from below once RRT* has converged (a few
// seconds on the suite's scenes; the driver reports its best length at the budget).
#pragma once

#include <ompl/base/Goal.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "footprint.hpp"

namespace reeds_shepp {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// What the geometric query needs: the map's box, the turning radius and the end poses.
struct Query {
    double x0, y0, x1, y1;       // the map's extent
    double rho;                  // the minimum turning radius, wheelbase / tan(steer_max)
    double start[3];             // x, y, theta
    double gx, gy, goal_radius;  // the goal disk
    double goal_heading, heading_tol;  // NaN: any heading
};

struct Result {
    bool solved = false;
    double first_time = NAN, first_length = NAN, final_length = NAN;
};

inline double wrap(double a) { return std::remainder(a, 2 * M_PI); }

// Poses within the goal disk, at the goal's heading within its tolerance. The distance
// counts a heading error as the travel of turning it at the minimum radius.
class Goal : public ob::GoalSampleableRegion {
public:
    Goal(const ob::SpaceInformationPtr &si, const Query &q) : ob::GoalSampleableRegion(si), q_(q) {
        setThreshold(1e-9);  // GoalRegion accepts distances strictly below it
    }
    double distanceGoal(const ob::State *st) const override {
        const auto *s = st->as<ob::SE2StateSpace::StateType>();
        double d = std::max(0.0, std::hypot(s->getX() - q_.gx, s->getY() - q_.gy) - q_.goal_radius);
        if (!std::isnan(q_.goal_heading))
            d += q_.rho * std::max(0.0, std::abs(wrap(s->getYaw() - q_.goal_heading)) - q_.heading_tol);
        return d;
    }
    void sampleGoal(ob::State *st) const override {
        auto *s = st->as<ob::SE2StateSpace::StateType>();
        double r = q_.goal_radius * std::sqrt(rng_.uniform01()), a = rng_.uniformReal(-M_PI, M_PI);
        s->setXY(q_.gx + r * std::cos(a), q_.gy + r * std::sin(a));
        s->setYaw(std::isnan(q_.goal_heading) ? rng_.uniformReal(-M_PI, M_PI)
                                              : wrap(q_.goal_heading + rng_.uniformReal(-q_.heading_tol, q_.heading_tol)));
    }
    unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

private:
    const Query &q_;
    mutable ompl::RNG rng_;
};

// RRT* on Reeds–Shepp curves until `budget` ends; the first and the best path's length.
// Motions are checked at poses `step` apart along the curve (the caller makes `step` small
// enough that no footprint point moves more than twice the footprint's margin between two).
// `budget()` makes a fresh termination condition of the run's budget for each solve.
inline Result plan(const Query &q, const footprint::Polygon &car, double step,
                   const std::function<ob::PlannerTerminationCondition()> &budget, const std::function<double()> &seconds) {
    auto space = std::make_shared<ob::ReedsSheppStateSpace>(q.rho);
    ob::RealVectorBounds b(2);
    b.setLow(0, q.x0);
    b.setLow(1, q.y0);
    b.setHigh(0, q.x1);
    b.setHigh(1, q.y1);
    space->setBounds(b);
    og::SimpleSetup ss(space);
    auto si = ss.getSpaceInformation();
    ss.setStateValidityChecker([&car, si](const ob::State *st) {
        const auto *s = st->as<ob::SE2StateSpace::StateType>();
        return si->satisfiesBounds(st) && car.free_at(s->getX(), s->getY(), s->getYaw());
    });
    si->setStateValidityCheckingResolution(step / space->getMaximumExtent());
    si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));  // one curve a motion
    ob::ScopedState<ob::SE2StateSpace> start(space);
    start->setXY(q.start[0], q.start[1]);
    start->setYaw(wrap(q.start[2]));
    ss.addStartState(start);
    ss.setGoal(std::make_shared<Goal>(si, q));
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    ss.setOptimizationObjective(objective);
    auto planner = std::make_shared<og::RRTstar>(si);
    ss.setPlanner(planner);
    ss.setup();

    // Until the first solution (a threshold of infinity makes any path good enough), then on.
    Result out;
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    ss.solve(budget());
    if (!ss.haveExactSolutionPath()) return out;
    out.solved = true;
    out.first_time = seconds();
    out.first_length = ss.getSolutionPath().length();
    objective->setCostThreshold(ob::Cost(0.0));
    ss.solve(budget());
    out.final_length = out.first_length;  // the shortest path the problem definition holds
    for (const auto &sol : ss.getProblemDefinition()->getSolutions())
        if (!sol.approximate_) out.final_length = std::min(out.final_length, sol.path_->length());
    return out;
}

}  // namespace reeds_shepp
