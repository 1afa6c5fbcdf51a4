#pragma once
/// \file
/// What a walker factory can do, told by a category tag (as Boost.Odeint's stepper categories
/// tell `integrate` what a stepper can do), so that the algorithms dispatch on a capability, not
/// on an exact type.
///
/// A factory is called as `walkers(settings, energy, start)` and returns a walker with run(),
/// status(), strides(), steps(), time(), max_energy_error() and integration_steps() (walker.hpp).
/// A factory whose walkers are the plain RK4 `Walker` of those arguments says so with
/// `using category = lockstep_walkers_tag;`: the scan, the stride map and Newton may then run
/// its walks in the lockstep lanes (lockstep.hpp, variational.hpp), which reproduce that walker
/// bit for bit, instead of calling it. The tag is inherited, so a factory that derives from or
/// wraps such a factory and re-exports its category keeps the lanes; any other factory's walkers
/// run one at a time, by its own call.
#include <type_traits>

namespace slipwalk {

/// A factory whose walkers run only as themselves, one at a time.
struct walker_factory_tag {};
/// A factory of plain RK4 walkers, which the lockstep lanes may run in its place.
struct lockstep_walkers_tag : walker_factory_tag {};

/// The category of factory `Walkers`: its nested `category`, or walker_factory_tag.
template <class Walkers>
struct walker_category {
  using type = walker_factory_tag;
};

template <class Walkers>
requires requires { typename Walkers::category; }
struct walker_category<Walkers> {
  using type = typename Walkers::category;
};

/// Whether the lockstep lanes may stand in for the walkers of `Walkers`.
template <class Walkers>
inline constexpr bool supports_lockstep =
    std::is_base_of_v<lockstep_walkers_tag, typename walker_category<std::remove_cvref_t<Walkers>>::type>;

} // namespace slipwalk
