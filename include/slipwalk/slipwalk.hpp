#pragma once
/// \file
/// The whole header-only core of slipwalk.
#include <slipwalk/events.hpp>
#include <slipwalk/grid.hpp>
#include <slipwalk/model.hpp>
#include <slipwalk/rk4.hpp>
#include <slipwalk/scan.hpp>
#include <slipwalk/trajectory.hpp>
#include <slipwalk/walker.hpp>
