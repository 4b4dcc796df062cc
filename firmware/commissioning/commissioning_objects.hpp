#pragma once
// The commissioning routine as the unit reports it (input block commissioning, 600-799):
// its state, phase, progress and error code, then every identified figure, one object
// each with its unit in its name. The input register map, `servopneu objects`, docs/plc.md
// and the golden address list walk kCommissioningObjects; the figures are those of
// IdentifiedFigures (commissioning_result.hpp), live while the routine runs and kept once
// it has ended (0 before the first run). Each row's offset is permanent: append new rows
// at the end, never renumber.
#include <cstddef>
#include <cstdint>

#include "firmware/commissioning/commissioning_result.hpp"
#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"

namespace servopneu::fw::commissioning {

// What the unit publishes of its routine. `phase` is the routine's phase number
// (Commissioning::Phase: 1 settle, 2-3 movement test, 4 static ramps, 5 velocity runs,
// 6 burst, 7 responses, 8 finished) and after an error the phase it stopped in.
template <typename Real = float>
struct CommissioningReport {
  CommissioningStatus status = CommissioningStatus::idle;
  std::uint16_t phase = 0;
  std::uint16_t progress_percent = 0;
  CommissioningError error = CommissioningError::none;
  IdentifiedFigures<Real> figures{};
};

template <typename Real>
struct CommissioningObjectRow {
  dictionary::ObjectInfo object;
  double (*get)(const CommissioningReport<Real>&);
};

namespace detail {
constexpr dictionary::ObjectInfo report_object(std::uint16_t offset, const char* name,
                                               dictionary::ObjectType type, const char* unit,
                                               double max, const char* doc) {
  return {dictionary::RegisterSpace::input,
          static_cast<std::uint16_t>(dictionary::input::kCommissioning.first + offset),
          name,
          type,
          unit,
          dictionary::Access::read_only,
          type == dictionary::ObjectType::f32 ? -3.4e38 : 0.0,
          max,
          0,
          doc};
}
constexpr dictionary::ObjectInfo figure(std::uint16_t offset, const char* name, const char* unit,
                                        const char* doc) {
  return report_object(offset, name, dictionary::ObjectType::f32, unit, 3.4e38, doc);
}
}  // namespace detail

#define SERVOPNEU_FIGURE(OFFSET, NAME, UNIT_TEXT, FIELD, DOC)                      \
  {                                                                                \
    detail::figure(OFFSET, NAME, UNIT_TEXT, DOC),                                  \
        [](const CommissioningReport<Real>& r) { return double(r.figures.FIELD); } \
  }

template <typename Real = float>
inline constexpr CommissioningObjectRow<Real> kCommissioningObjects[] = {
    {detail::report_object(0, "commissioning.state", dictionary::ObjectType::u16, "", 3,
                           "0 idle, 1 running, 2 done (the axis model is written), 3 error"),
     [](const CommissioningReport<Real>& r) { return double(static_cast<int>(r.status)); }},
    {detail::report_object(1, "commissioning.phase", dictionary::ObjectType::u16, "", 8,
                           "1 settle, 2-3 movement test, 4 static ramps, 5 velocity runs, "
                           "6 burst, 7 responses, 8 finished; after an error the phase it "
                           "stopped in"),
     [](const CommissioningReport<Real>& r) { return double(r.phase); }},
    {detail::report_object(2, "commissioning.progress", dictionary::ObjectType::u16, "%", 100,
                           "share of the routine done, 0-100"),
     [](const CommissioningReport<Real>& r) { return double(r.progress_percent); }},
    {detail::report_object(3, "commissioning.error", dictionary::ObjectType::u16, "", 65535,
                           "the routine's error code (docs/commissioning.md), 0 none"),
     [](const CommissioningReport<Real>& r) { return double(static_cast<int>(r.error)); }},
    {detail::report_object(4, "commissioning.has_pressures", dictionary::ObjectType::u16, "0/1", 1,
                           "1: the routine measured with chamber pressure sensors"),
     [](const CommissioningReport<Real>& r) { return r.figures.has_pressures ? 1.0 : 0.0; }},
    {detail::report_object(5, "commissioning.mass_from_pressures", dictionary::ObjectType::u16,
                           "0/1", 1,
                           "1: the moving mass came from the pressure force, 0: from the "
                           "natural frequency"),
     [](const CommissioningReport<Real>& r) { return r.figures.mass_from_pressures ? 1.0 : 0.0; }},
    SERVOPNEU_FIGURE(6, "commissioning.movement_test_travel_m", "m", movement_test_travel_m,
                     "largest excursion from the start during the movement test"),
    SERVOPNEU_FIGURE(8, "commissioning.overlap_positive", "u", overlap_positive,
                     "command where motion starts, positive direction (velocity line's zero)"),
    SERVOPNEU_FIGURE(10, "commissioning.overlap_negative", "u", overlap_negative,
                     "command where motion starts, negative direction (magnitude)"),
    SERVOPNEU_FIGURE(12, "commissioning.overlap", "u", overlap, "spool overlap: mean of the two"),
    SERVOPNEU_FIGURE(14, "commissioning.null_offset", "u", null_offset,
                     "the spool's true closed centre (middle of the two zeros)"),
    SERVOPNEU_FIGURE(16, "commissioning.breakaway_command_positive", "u",
                     breakaway_command_positive, "command at which the piston broke away, +"),
    SERVOPNEU_FIGURE(18, "commissioning.breakaway_command_negative", "u",
                     breakaway_command_negative, "command at which the piston broke away, -"),
    SERVOPNEU_FIGURE(20, "commissioning.breakaway_friction_n", "N", breakaway_friction_n,
                     "static (breakaway) friction"),
    SERVOPNEU_FIGURE(22, "commissioning.coulomb_friction_n", "N", coulomb_friction_n,
                     "Coulomb friction (pressure sensors only, else 0)"),
    SERVOPNEU_FIGURE(24, "commissioning.viscous_friction_n_s_per_m", "N s/m",
                     viscous_friction_n_s_per_m, "viscous friction (pressure sensors only)"),
    SERVOPNEU_FIGURE(26, "commissioning.load_force_n", "N", load_force_n,
                     "steady external load (pressure sensors only)"),
    SERVOPNEU_FIGURE(28, "commissioning.velocity_gain_positive_m_s", "m/s",
                     velocity_gain_positive_m_s,
                     "speed per unit command beyond the overlap, positive direction"),
    SERVOPNEU_FIGURE(30, "commissioning.velocity_gain_negative_m_s", "m/s",
                     velocity_gain_negative_m_s,
                     "speed per unit command beyond the overlap, negative direction"),
    SERVOPNEU_FIGURE(32, "commissioning.max_acceleration_m_s2", "m/s^2", max_acceleration_m_s2,
                     "largest acceleration of the full-command burst"),
    SERVOPNEU_FIGURE(34, "commissioning.max_deceleration_m_s2", "m/s^2", max_deceleration_m_s2,
                     "largest deceleration of the full-command burst"),
    SERVOPNEU_FIGURE(36, "commissioning.moving_mass_kg", "kg", moving_mass_kg,
                     "identified moving mass (0: not identified, the model keeps its own)"),
    SERVOPNEU_FIGURE(38, "commissioning.frequency_0.position_m", "m", frequency[0].position_m,
                     "first natural-frequency test position"),
    SERVOPNEU_FIGURE(40, "commissioning.frequency_0.natural_frequency_rad_s", "rad/s",
                     frequency[0].natural_frequency_rad_s, "air-spring natural frequency there"),
    SERVOPNEU_FIGURE(42, "commissioning.frequency_0.stiffness_n_per_m", "N/m",
                     frequency[0].stiffness_n_per_m,
                     "air-spring stiffness there (pressure sensors only)"),
    SERVOPNEU_FIGURE(44, "commissioning.frequency_1.position_m", "m", frequency[1].position_m,
                     "second natural-frequency test position"),
    SERVOPNEU_FIGURE(46, "commissioning.frequency_1.natural_frequency_rad_s", "rad/s",
                     frequency[1].natural_frequency_rad_s, "air-spring natural frequency there"),
    SERVOPNEU_FIGURE(48, "commissioning.frequency_1.stiffness_n_per_m", "N/m",
                     frequency[1].stiffness_n_per_m,
                     "air-spring stiffness there (pressure sensors only)"),
    SERVOPNEU_FIGURE(50, "commissioning.frequency_2.position_m", "m", frequency[2].position_m,
                     "third natural-frequency test position"),
    SERVOPNEU_FIGURE(52, "commissioning.frequency_2.natural_frequency_rad_s", "rad/s",
                     frequency[2].natural_frequency_rad_s, "air-spring natural frequency there"),
    SERVOPNEU_FIGURE(54, "commissioning.frequency_2.stiffness_n_per_m", "N/m",
                     frequency[2].stiffness_n_per_m,
                     "air-spring stiffness there (pressure sensors only)"),
    SERVOPNEU_FIGURE(56, "commissioning.level_0.command_positive", "u", command_positive[0],
                     "command of the slowest positive velocity run"),
    SERVOPNEU_FIGURE(58, "commissioning.level_0.velocity_positive_m_s", "m/s",
                     velocity_positive_m_s[0], "speed measured in that run"),
    SERVOPNEU_FIGURE(60, "commissioning.level_0.command_negative", "u", command_negative[0],
                     "command of the slowest negative velocity run"),
    SERVOPNEU_FIGURE(62, "commissioning.level_0.velocity_negative_m_s", "m/s",
                     velocity_negative_m_s[0], "speed measured in that run"),
    SERVOPNEU_FIGURE(64, "commissioning.level_1.command_positive", "u", command_positive[1],
                     "command of the middle positive velocity run"),
    SERVOPNEU_FIGURE(66, "commissioning.level_1.velocity_positive_m_s", "m/s",
                     velocity_positive_m_s[1], "speed measured in that run"),
    SERVOPNEU_FIGURE(68, "commissioning.level_1.command_negative", "u", command_negative[1],
                     "command of the middle negative velocity run"),
    SERVOPNEU_FIGURE(70, "commissioning.level_1.velocity_negative_m_s", "m/s",
                     velocity_negative_m_s[1], "speed measured in that run"),
    SERVOPNEU_FIGURE(72, "commissioning.level_2.command_positive", "u", command_positive[2],
                     "command of the fastest positive velocity run"),
    SERVOPNEU_FIGURE(74, "commissioning.level_2.velocity_positive_m_s", "m/s",
                     velocity_positive_m_s[2], "speed measured in that run"),
    SERVOPNEU_FIGURE(76, "commissioning.level_2.command_negative", "u", command_negative[2],
                     "command of the fastest negative velocity run"),
    SERVOPNEU_FIGURE(78, "commissioning.level_2.velocity_negative_m_s", "m/s",
                     velocity_negative_m_s[2], "speed measured in that run"),
};

#undef SERVOPNEU_FIGURE

// The rows a PLC-side program looks up first (their addresses: the rows' own).
namespace report_row {
inline constexpr std::size_t state = 0;
inline constexpr std::size_t phase = 1;
inline constexpr std::size_t progress = 2;
inline constexpr std::size_t error = 3;
}  // namespace report_row

template <typename Real = float>
constexpr std::uint16_t report_address(std::size_t row) {
  return kCommissioningObjects<Real>[row].object.address;
}

static_assert(IdentifiedFigures<float>::kFrequencyPoints == 3 &&
                  IdentifiedFigures<float>::kLevels == 3,
              "one row per frequency point and velocity level: rows to add here");

}  // namespace servopneu::fw::commissioning
