// Fuzzes io::read_frame on arbitrary bytes (the input is the file). Any outcome but a
// frame or an InputError is a finding; an accepted frame must satisfy the validity rules
// of frame_io.hpp (checked again here for the sizes).
//
// Not in scripts/fuzz.sh's default set: within a minute it finds heap-buffer-overflow
// reads inside libhdf5 1.10.8 itself (H5O__msg_iterate_real under H5Aexists, decoding a
// corrupt attribute message), which io cannot prevent; see tests/fuzz/README.md. Run it
// explicitly (scripts/fuzz.sh 60 frame_bytes) to look for io findings on real bytes,
// such as the allocation of gigabytes for a dataset a corrupt file claims.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gcm::fuzz::InputFile input(".h5");
  const std::filesystem::path& path = input.write(data, size);
  gcm::Frame frame;
  try {
    frame = gcm::io::read_frame(path);
  } catch (const gcm::InputError&) {
    return 0;
  }
  const auto n = frame.packing.radii.size();
  const std::size_t m = frame.contacts.i.size();
  if (frame.packing.positions.cols() != n ||
      static_cast<long>(frame.packing.material.size()) != n || frame.contacts.j.size() != m ||
      frame.contacts.force.size() != m || frame.contacts.radius.size() != m ||
      frame.contacts.overlap.size() != m || frame.contacts.nonlocal.size() != m ||
      !(frame.die.z_lower < frame.die.z_upper) || !(frame.die.radius > 0.0) || frame.law.empty()) {
    __builtin_trap();
  }
  return 0;
}
