// CSV export of a packing (the example-data generator, tests), read back exactly by
// read_packing.
#include <fmt/format.h>

#include <iterator>
#include <stdexcept>

#include "atomic_file.hpp"
#include "gcm/io/packing_io.hpp"

namespace gcm::io {

void write_packing_csv(const std::filesystem::path& file, const Packing& packing) {
  if (const std::string problem = packing.validate(); !problem.empty()) {
    throw std::invalid_argument("write_packing_csv: " + problem);
  }
  fmt::memory_buffer text;
  fmt::format_to(std::back_inserter(text), "x,y,z,r,material\n");
  for (int k = 0; k < packing.size(); ++k) {
    // fmt's "{}" for a double is the shortest text that reads back to the same double.
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{}\n", packing.positions(0, k),
                   packing.positions(1, k), packing.positions(2, k), packing.radii[k],
                   packing.material[static_cast<std::size_t>(k)]);
  }
  detail::write_file_atomically(file, std::string_view(text.data(), text.size()));
}

}  // namespace gcm::io
