#include "gcm/solver/contact_law.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "gcm/core/error.hpp"
#include "gcm/solver/hertz_law.hpp"
#include "gcm/solver/nonlocal_law.hpp"

namespace gcm::solver {
namespace {

// The registry: a new built-in law is one file pair and one row here.
std::vector<ContactLawEntry>& registry() {
  static std::vector<ContactLawEntry> laws{
      {"hertz", &HertzLaw::make},
      {"nonlocal", &NonlocalLaw::make},
  };
  return laws;
}

}  // namespace

std::span<const ContactLawEntry> contact_laws() {
  return registry();
}

void register_contact_law(const ContactLawEntry& entry) {
  for (const ContactLawEntry& known : registry()) {
    if (known.name == entry.name) {
      throw std::invalid_argument("contact law '" + std::string(entry.name) +
                                  "' is already registered");
    }
  }
  registry().push_back(entry);
}

std::unique_ptr<ContactLaw> make_contact_law(const LawConfig& section) {
  std::string names;
  for (const ContactLawEntry& entry : registry()) {
    if (entry.name == section.type) return entry.make(section);
    names += (names.empty() ? "" : ", ") + std::string(entry.name);
  }
  throw InputError(section.where + ".type: unknown law '" + section.type +
                   "' (registered: " + names + ")");
}

std::unique_ptr<ContactLaw> make_contact_law(std::string_view name) {
  LawConfig section;
  section.type = std::string(name);
  return make_contact_law(section);
}

LawConfig resolved(const LawConfig& section) {
  LawConfig out = section;
  out.settings = make_contact_law(section)->settings();
  // Sorted by key, as io reads a section: a resolved section compares equal to its reading.
  std::sort(out.settings.begin(), out.settings.end(),
            [](const LawSetting& a, const LawSetting& b) { return a.key < b.key; });
  return out;
}

}  // namespace gcm::solver
