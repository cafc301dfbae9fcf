// Supported ranges of the physical inputs (docs/hardening.md), the YAML number grammar shared by
// the tank file and the command line, bounded reading of input files, and message formatting.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fem/number_format.hpp"

namespace sloshfem {

// A physical quantity's supported closed range [low, high] of magnitudes, with its unit. Outside
// it the geometry predicates, the mesher or the fits lose their precision (docs/hardening.md).
struct Quantity {
  double low, high;
  std::string_view unit;
};

namespace limits {
inline constexpr Quantity kLength{1e-4, 1e5, "m"};        // radii, lengths, semi-axes, fill height, mesh sizes
inline constexpr Quantity kCoordinate{0.0, 1e5, "m"};     // |x| of origin, surface vertices, body.cg, points
inline constexpr Quantity kDensity{1e-2, 1e5, "kg/m^3"};
inline constexpr Quantity kGravity{1e-6, 1e4, "m/s^2"};   // |gravity|, the apparent acceleration
inline constexpr Quantity kMass{1e-6, 1e12, "kg"};        // body.mass
inline constexpr Quantity kInertia{0.0, 1e18, "kg m^2"};  // |body.inertia entries|
inline constexpr Quantity kDomeRatio{1e-2, 1e2, ""};      // ellipsoidal dome height / radius
// Largest / smallest semi-axis of an ellipsoid tank: an oblate one half full took 4.6 s at 20,
// 14 s at 33 and over 40 s at 50 in the meridian eigen-solves; 1:1000 ones did not finish meshing.
inline constexpr double kMaxEllipsoidAspect = 20.0;
inline constexpr Quantity kForce{0.0, 1e12, "N"};         // |excitation amplitude components|
inline constexpr Quantity kFrequency{0.0, 1e4, "Hz"};     // sine-sweep f0, f1
inline constexpr Quantity kTime{1e-9, 1e9, "s"};          // time_step, end_time, sweep duration
inline constexpr Quantity kStartTime{0.0, 1e9, "s"};      // |excitation start|
inline constexpr Quantity kGravityLevel{1e-6, 1e4, "m/s^2"};  // sweep --gravity-levels
inline constexpr int kMaxModes = 1000;                    // analysis.modes, simulation.modes, --modes
inline constexpr long long kMaxSteps = 10'000'000;        // simulate: ceil(end_time / time_step)
inline constexpr long long kMaxOutputRows = 1'000'000;    // simulate: steps / output_every rows kept
inline constexpr std::uintmax_t kMaxTankFileBytes = 1u << 20;      // 1 MiB YAML
inline constexpr std::uintmax_t kMaxSurfaceFileBytes = 64u << 20;  // 64 MiB STL / OFF / OBJ / PLY
// Triangles of one surface file after polygons are split into fans: above every binary STL the
// byte limit admits (1,342,176), and it bounds the corners held (about 110 MB) before any check.
inline constexpr std::size_t kMaxSurfaceTriangles = 1'500'000;
inline constexpr std::uintmax_t kMaxTableFileBytes = 16u << 20;    // 16 MiB excitation CSV
inline constexpr std::uintmax_t kMaxProfileFileBytes = 16u << 20;  // 16 MiB revolution profile (z r lines)
inline constexpr std::size_t kMaxProfilePoints = 1'000'000;        // points of one revolution profile
inline constexpr std::size_t kMaxLevels = 1000;                    // sweep --fill levels, schedule rows
}  // namespace limits

// The problem with magnitude |x| for quantity q ("1e+300 is out of the supported range"), or
// nothing when |x| is in range. Zero passes when q.low is 0.
std::optional<std::string> out_of_range(double x, const Quantity& q);

// "a length in [0.0001, 1e+05] m" style text for the `expected` part of a message.
std::string supported_range(const Quantity& q);

// YAML 1.2 core-schema float: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?, or
// [-+]?.inf / .nan in their three spellings. Hex, octal, "inf", "1_000" and spaces are not numbers.
bool parse_yaml_float(std::string_view s, double& x);

// Text safe for a one-line terminal message: newlines become spaces, other control bytes and DEL
// are written as \xHH, so an escape sequence in a file name or value cannot drive the terminal.
std::string escape_for_message(std::string_view text);

// Reads a whole regular file of at most max_bytes; `what` names it in messages ("tank file").
// Devices, FIFOs and directories are refused before reading a byte, so /dev/zero fails at once.
// Throws InputError "<path>: <problem> (expected <expected>)".
std::string read_input_file(const std::string& path, std::string_view what, std::uintmax_t max_bytes,
                            std::string_view expected);

// Digests of the input files read completely so far through read_input_file or InputFile, in the
// order first read (a file read again replaces its digest): the input hash of a sweep or schedule
// covers every file its inputs pulled in (profiles, surfaces, internals, vehicle tanks, tables),
// not only the ones a caller thought to list.
std::vector<std::string> input_file_digests();

}  // namespace sloshfem
