// SPDX-License-Identifier: MIT
// Every public header in one translation unit (frictionlab/frictionlab.hpp): names defined by two
// headers, or headers that need another included first, fail to compile here. The contracts of
// every model are checked once more side by side.
#include <gtest/gtest.h>

#include "frictionlab/frictionlab.hpp"

namespace fl = frictionlab;

static_assert(fl::plant::Plant<fl::plant::Inertia> && fl::plant::Plant<fl::plant::GearTrain> &&
              fl::plant::Plant<fl::plant::FeedDrive>);
static_assert(fl::estimate::FrictionEstimator<fl::estimate::FrictionKf<fl::estimate::TwoBody, 2>>);
static_assert(fl::estimate::FrictionEstimator<fl::estimate::AdaptiveDahl<fl::estimate::RigidBody>>);
static_assert(fl::estimate::FrictionCompensator<fl::estimate::AdaptiveLuGre>);
static_assert(fl::estimate::FrictionCompensator<fl::control::DahlCompensator>);
static_assert(fl::control::SampledControllerFor<fl::control::FeedDriveController, fl::plant::FeedDrive>);
static_assert(fl::control::SampledControllerFor<
              fl::control::CompensatedPid<fl::estimate::FrictionKf<fl::estimate::TwoBody, 3>>, fl::plant::GearTrain>);
static_assert(fl::Stateful<fl::control::Pid> && fl::Stateful<fl::control::PdObserver> &&
              fl::Stateful<fl::control::SmcContouring> && fl::Stateful<fl::estimate::DisturbanceObserver>);
// A compensator that does not return a Status is not one.
struct NotACompensator {
  static constexpr std::array<fl::SignalInfo, 0> signal_names{};
  void step(const fl::estimate::Sample&, double, double&) noexcept {}
  void signal_values(double*) const noexcept {}
  int state() const noexcept { return 0; }
  void reset() noexcept {}
};
static_assert(!fl::estimate::FrictionCompensator<NotACompensator>);

TEST(Umbrella, OneVelocitySourceForEveryComponent) {
  // The Dahl compensator, the Eq. 4 compensator and the observer once each defined their own enum.
  fl::control::DahlCompensatorParams dahl;
  fl::control::StaticCompensatorParams eq4;
  fl::estimate::DisturbanceObserverParams observer;
  EXPECT_EQ(fl::enum_name(dahl.velocity_source), "reference");
  EXPECT_EQ(fl::enum_name(eq4.velocity), "reference");
  EXPECT_EQ(fl::enum_name(observer.velocity_source), "measured");
  fl::VelocitySource parsed{};
  EXPECT_TRUE(fl::enum_from_name("measured", parsed));
  EXPECT_EQ(parsed, fl::VelocitySource::kMeasured);
}
