// advance() must not allocate (it runs inside the real-time twin's 2 ms tick). The global
// operator new of this test executable counts calls; the count must not move while the model
// advances, in every integrator and actuator mode, nor while the sensors follow it.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "plant/position_sensor.hpp"
#include "plant_test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace servopneu::plant {
namespace {

TEST(NoAllocation, AdvanceAndSensorsDoNotAllocate) {
  for (const IntegratorMode mode : {IntegratorMode::fast, IntegratorMode::reference}) {
    for (const ActuatorKind kind : {ActuatorKind::proportional, ActuatorKind::onoff}) {
      AxisParams p = test::preset("dsnu25");
      p.integrator.mode = mode;
      p.valve.kind = kind;
      p.load.external_force_n = {{0.0, 0.0}, {0.5, 20.0}};
      AxisModel model(p);
      model.reset_at_rest(0.1);
      IncrementalEncoder encoder(p.sensor);
      SsiTransducer ssi(p.sensor);
      encoder.reset(model.state().x_m);
      ssi.reset(model.state().time_s, model.state().x_m);
      const long before = g_allocations.load();
      for (int k = 0; k < 500; ++k) {
        const double volts = (k / 50) % 2 ? 8.0 : 2.0;
        const auto mask = static_cast<std::uint8_t>((k / 50) % 2 ? 0b1001 : 0b0110);
        model.advance(0.002, ActuatorCommand{volts, mask});
        encoder.update(model.substep_positions());
        ssi.update(model.substep_positions());
        (void)ssi.read_frame(model.state().time_s);
        (void)model.outputs();
      }
      EXPECT_EQ(g_allocations.load(), before)
          << (mode == IntegratorMode::fast ? "fast" : "reference") << " "
          << (kind == ActuatorKind::onoff ? "onoff" : "proportional");
      EXPECT_NE(model.state().x_m, 0.1);  // it did move
    }
  }
}

TEST(NoAllocation, ACopiedModelAllocatesAtMostOnceMore) {
  AxisModel original(test::preset("dsnu25"));
  original.reset_at_rest(0.1);
  AxisModel copy = original;
  copy.advance(0.002, ActuatorCommand{8.0, 0});  // may restore the sample buffer's capacity
  const long before = g_allocations.load();
  for (int k = 0; k < 200; ++k) copy.advance(0.002, ActuatorCommand{8.0, 0});
  EXPECT_EQ(g_allocations.load(), before);
}

}  // namespace
}  // namespace servopneu::plant
