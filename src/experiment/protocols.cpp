#include "scooter/experiment/protocols.hpp"

#include <stdexcept>

namespace scooter::experiment {

const std::vector<ProtocolInfo>& protocolRegistry() {
  // DESIGN §4. 8.1 and 8.2 re-trigger up to 3 times; 8.3's user "until the target object was
  // retrieved" (§8.2, whose metrics 8.3 keeps), changing something after each failure: 5.
  static const std::vector<ProtocolInfo> registry = {
      {ProtocolId::kIsolation, "isolation", "8.1", 15, 3, "isolation.xml", false, false, false},
      {ProtocolId::kInsitu, "insitu", "8.2", 5, 3, "kitchen_insitu.xml", true, false, true},
      {ProtocolId::kPnp, "pnp", "8.3", 3, 5, "kitchen_pnp.xml", true, false, false},
      {ProtocolId::kSelection, "selection", "8.4", 50, 3, "isolation.xml", false, true, false},
  };
  return registry;
}

const ProtocolInfo* findProtocol(const std::string& name) {
  for (const auto& p : protocolRegistry())
    if (name == p.name) return &p;
  return nullptr;
}

const std::string& protocolList() {
  static const std::string list = [] {
    std::string text;
    for (const auto& p : protocolRegistry())
      text += (text.empty() ? "" : ", ") + std::string(p.name) + " (" + p.section + ")";
    return text;
  }();
  return list;
}

const ProtocolInfo& protocolNamed(const std::string& name) {
  if (const ProtocolInfo* p = findProtocol(name)) return *p;
  throw std::invalid_argument("unknown protocol '" + name +
                              "' (this build runs: " + protocolList() + ")");
}

}  // namespace scooter::experiment
