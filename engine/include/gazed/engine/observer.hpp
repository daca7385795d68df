#pragma once
// The record hook (docs/figures.md "The record"): what the engine did with each VAL frame,
// handed to an observer the shell installs (Engine::set_observer). Typed, no I/O: the floor-3
// recorder (sim/loop/run_record.hpp) turns it into the rows of a run's record. With no
// observer installed the engine pays one null test per frame.

#include "gazed/control/sample_gate.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/engine/supervisor.hpp"
#include "gazed/kinematics/loc.hpp"

#include <cstdint>
#include <optional>

namespace gazed::engine {

/// One VAL frame as the engine handled it.
struct FrameObservation {
  enum class Fate : std::uint8_t {
    non_finite,  ///< the location is not finite: ignored
    refused,     ///< the sample gate refused it (`verdict`)
    taken,       ///< the gate took it; the phase did not step the stabilizer
    stepped,     ///< the stabilizer stepped on it (`step`); its commands are applied
  };
  double t_now_s = 0;           ///< when the engine handled it (the read's stamp)
  double t_sample_s = 0;        ///< the frame's stamp (ValFrame::t_s)
  double age_s = 0;             ///< how long before the stamp VAL took the pose
  std::optional<kin::Loc> loc;  ///< as VAL reported it (mm, rad); none when not finite
  Fate fate = Fate::non_finite;
  control::SampleGate::Verdict verdict = control::SampleGate::Verdict::accepted;
  Phase phase = Phase::starting;              ///< after the frame
  const control::StepResult* step = nullptr;  ///< when stepped (valid during the call)
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_frame(const FrameObservation& frame) = 0;
};

}  // namespace gazed::engine
