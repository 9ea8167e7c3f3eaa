// The fuzz targets: each takes one input as a reader would get it from a
// file. A refusal (DiagramError, RunError, ParamError, std::invalid_argument)
// is a correct answer; only a crash, a hang, a sanitizer report or any other
// exception is a finding. The same functions run under libFuzzer
// (tools/fuzz) and, on the kept inputs of regressions/ and seeds/, in the
// test suite.
#pragma once

#include <string>

namespace e2e::fuzz {

// A diagram file: loaded, flattened, wired, scheduled, fused, and run for up
// to 64 steps (SeismicNoise, whose design takes up to a second, left out).
void Diagram(const std::string& data);
// A parameter value: evaluated in a scope with a few names.
void Expression(const std::string& data);
// A foton filter file: read, every section's cascade made, every design
// string parsed and discretized.
void Foton(const std::string& data);
// A foton design string, parsed and discretized at 16384 Hz.
void Design(const std::string& data);
// A CSV file, read both ways (with and without empty fields).
void Csv(const std::string& data);
// A sweep's settings, one per line, as the command line's options take
// them: "set NAME=…", "seeds N", "seed N", "duration S", "rate HZ", "probe
// P", "reduce R", "segment N", "members I:J". Over a fixed diagram whose
// parameters shape its run (a block's rate, a probe's interval, a matrix's
// size, the run's rate): checked, every setting built and compared with
// the first, and the first members run (each for at most 8192 steps).
void Sweep(const std::string& data);

// Structured targets: the bytes choose a diagram (blocks, parameters from a
// table of ordinary and extreme values, and wiring), which is then built,
// run for a few steps and analysed (modes, a transfer function). Every
// diagram they make is valid XML, so the fuzzer spends its time on the
// engine, not on the reader.
// Continuous groups: RigidBody, StateSpace, TransferFunction, Integrator,
// Gain, Sum, digital Filters and Delays, wired at random (loops included).
void Continuous(const std::string& data);
// Optical networks within the limits: a laser, modulators, mirrors, beam
// splitters, spaces, photodiodes and isolators joined at random.
void Light(const std::string& data);

}  // namespace e2e::fuzz
