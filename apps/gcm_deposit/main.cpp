// gcm-deposit: writes a ballistic-deposition bed as a CSV packing (x,y,z,r,material),
// the generator of the example packings in data/.
#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "gcm/core/error.hpp"
#include "gcm/io/packing_io.hpp"
#include "gcm/solver/deposition.hpp"

namespace {

constexpr std::string_view kUsage =
    R"(usage: gcm-deposit --count N --radius R --die-diameter D [--seed S] --out FILE.csv

Deposits N equal spheres of radius R (m) ballistically, with restructuring, in a
cylindrical die of diameter D (m) on a lower punch at z = 0, and writes them as a
CSV packing (x,y,z,r,material; SI units) for gcm-simulate's "bed": {"method": "file"}.
)";

double parse_number(std::string_view flag, std::string_view text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(std::string(text), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0) || value > 1e12) {
    throw gcm::InputError(fmt::format("{}: expected a positive number, got '{}'", flag, text));
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    double count = 0, radius = 0, diameter = 0, seed = 1;
    std::string out;
    for (int k = 1; k < argc; ++k) {
      const std::string_view arg = argv[k];
      if (arg == "--help") {
        fmt::print("{}", kUsage);
        return 0;
      }
      if (k + 1 >= argc)
        throw gcm::InputError(fmt::format("unknown argument or missing value '{}'", arg));
      const std::string_view value = argv[++k];
      if (arg == "--count") {
        count = parse_number(arg, value);
      } else if (arg == "--radius") {
        radius = parse_number(arg, value);
      } else if (arg == "--die-diameter") {
        diameter = parse_number(arg, value);
      } else if (arg == "--seed") {
        seed = parse_number(arg, value);
      } else if (arg == "--out") {
        out = value;
      } else {
        throw gcm::InputError(fmt::format("unknown argument '{}'", arg));
      }
    }
    if (count < 1 || radius <= 0 || diameter <= 0 || out.empty()) {
      throw gcm::InputError("--count, --radius, --die-diameter and --out are required");
    }
    gcm::Packing packing;
    packing.radii = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(count), radius);
    packing.material.assign(packing.radii.size(), 0);
    packing.materials = {gcm::Material{.young_modulus = 1.0, .poisson_ratio = 0.0}};
    gcm::solver::DepositionOptions options;
    options.die_radius = 0.5 * diameter;
    options.seed = static_cast<std::uint64_t>(seed);
    const auto summary = gcm::solver::deposit_ballistic(packing.radii, options, packing.positions);
    if (!summary.ok()) throw gcm::InputError(summary.message);
    gcm::io::write_packing_csv(out, packing);
    fmt::print(stderr, "gcm-deposit: {}\n", summary.brief_report());
    return 0;
  } catch (const gcm::InputError& error) {
    fmt::print(stderr, "gcm-deposit: {}\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    fmt::print(stderr, "gcm-deposit: error: {}\n", error.what());
    return 1;
  }
}
