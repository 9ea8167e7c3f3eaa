// How an optical component declares its light (docs/optics.md,
// "Interferometers from components").
//
// An optical component is a block whose optical ports (Signature::Optical)
// are joined to other components' by connections that carry light both
// ways. It is never run alone: when a model is built, every set of
// components joined by light becomes one block, an optical network
// (engine/model/Optics.h), which steps all their fields together. What a
// component tells the network is this description: how light entering one
// of its ports leaves at another, what it emits, what it delays, and which
// of its outputs are read from the light. The engine knows no component by
// name; each component's file in primitives/ (Mirror.cc, Space.cc, …)
// declares its own.
//
// Conventions. A field is a vector of frequency components (the carrier and
// its sidebands, offsets f_j from the laser's frequency ν0), complex
// amplitudes in √W, in the frame of the laser's own phase. A displacement x
// of a surface that light reflects from changes the light's path by
// lever·x: the field is multiplied by e^{−i·k_j·lever·(x + offset)}, with
// k_j = 2π(ν0 + dnu + f_j)/c.
#pragma once

#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace e2e {

class Block;

// Light entering optical port `from` leaves at port `to`, multiplied by
// `amplitude` (and by the displacement's phase if `input` ≥ 0; and mixed
// into the other frequency components by the part's modulation if
// `modulated`).
struct OpticalCoupling {
  int from = 0, to = 0;
  std::complex<double> amplitude = 1.0;
  int input = -1;     // the scalar input that moves the surface [m], or −1
  double lever = 0;   // the path's change per unit of that input
  double offset = 0;  // a static displacement added to the input [m]
  bool modulated = false;
};

// An output read from the light at the component.
struct OpticalReading {
  enum class What { kPower, kDemodI, kDemodQ, kForce } what = What::kPower;
  int output = 0;  // the component's scalar output
  // kPower, kDemod*: the light entering optical port `port`.
  int port = 0;
  double f_demod = 0;  // Hz, a difference of two of the network's frequencies
  double phase = 0;    // rad: I + iQ = 2·Σ E_j·Ē_k·e^{−i·phase} over f_j − f_k = f_demod
  // kPower, kDemod*: shot noise, or none (noise < 0). The component's input
  // `noise` carries unit white Gaussian samples n (from its noise source,
  // OpticalPart::noise_source); the reading adds √(variance·h·ν·P·rate)·n,
  // P the power it reads at that step: a one-sided density 2·variance·h·ν·P
  // (1 for the power, 2 for a demodulated signal, whose mixer folds the
  // noise at f_demod ± f onto f).
  int noise = -1;
  double variance = 1;
  // kForce: Σ weight·P/c over the terms, P the power entering (`entering`)
  // or leaving port `port`.
  struct Term {
    int port;
    bool entering;
    double weight;
  };
  std::vector<Term> terms;
};

struct OpticalPart {
  std::vector<OpticalCoupling> couplings;
  // A space: light entering port 0 leaves port 1 `length` later, and the
  // other way (the carrier's macroscopic phase taken as a whole number of
  // turns, the sidebands' e^{−2πi·f_j·length/c} kept).
  double length = 0;
  // A source: emits at `source_port` the carrier √(power·(1 + intensity))
  // at wavelength `wavelength`, its frequency deviated by input `dnu_input`;
  // light arriving at it is absorbed.
  bool source = false;
  int source_port = 0;
  double power = 0, wavelength = 0;
  int dnu_input = -1, intensity_input = -1;
  bool steady = true;  // the network starts lit (its steady state) or dark
  int substeps = 0;    // sub-steps per step (0: as the loops need)
  // A phase modulator: component f_j goes to f_j + m·f_mod with amplitude
  // bessel[m + N] (m = −N … N) on its modulated couplings.
  double f_mod = 0;
  std::vector<double> bessel;
  std::vector<OpticalReading> readings;
  // The source of the readings' shot noise: a block whose output k drives
  // the component's input noise_inputs[k] (added to the model beside the
  // network, named after the component, "<component>.shot").
  std::function<std::unique_ptr<Block>()> noise_source;
  std::vector<int> noise_inputs;
};

}  // namespace e2e
