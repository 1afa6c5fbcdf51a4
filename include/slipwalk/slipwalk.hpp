#pragma once
/// \file
/// The whole header-only core of slipwalk.
#include <slipwalk/events.hpp>
#include <slipwalk/fixed_points.hpp>
#include <slipwalk/grid.hpp>
#include <slipwalk/guards.hpp>
#include <slipwalk/lockstep.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/outcomes.hpp>
#include <slipwalk/parameters.hpp>
#include <slipwalk/phase_machine.hpp>
#include <slipwalk/rk4.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/stride_map.hpp>
#include <slipwalk/trajectory.hpp>
#include <slipwalk/walker.hpp>
#include <slipwalk/walker_category.hpp>
