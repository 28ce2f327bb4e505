#include "gcm/solver/contact_law.hpp"

#include <array>
#include <string>

#include "gcm/core/error.hpp"
#include "gcm/solver/hertz_law.hpp"
#include "gcm/solver/nonlocal_law.hpp"

namespace gcm::solver {
namespace {

// The registry: a new law is one file pair and one row here.
constexpr std::array kLaws{
    ContactLawEntry{"hertz",
                    [](const NonlocalOptions&) -> std::unique_ptr<ContactLaw> {
                      return std::make_unique<HertzLaw>();
                    }},
    ContactLawEntry{"nonlocal",
                    [](const NonlocalOptions& options) -> std::unique_ptr<ContactLaw> {
                      return std::make_unique<NonlocalLaw>(options);
                    }},
};

}  // namespace

std::span<const ContactLawEntry> contact_laws() {
  return kLaws;
}

std::unique_ptr<ContactLaw> make_contact_law(std::string_view name,
                                             const NonlocalOptions& options) {
  std::string names;
  for (const auto& entry : kLaws) {
    if (entry.name == name) return entry.make(options);
    names += (names.empty() ? "" : ", ") + std::string(entry.name);
  }
  throw InputError("unknown contact law '" + std::string(name) + "' (registered: " + names + ")");
}

}  // namespace gcm::solver
