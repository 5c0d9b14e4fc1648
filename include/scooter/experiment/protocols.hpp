#pragma once
// The paper's protocols, typed once: what `run`, `report`, `regress`, `ladder` and `sweep` know
// of each (the results library: no twin). A protocol's trial lives in its own file of
// src/experiment/ (isolation.cpp, selection.cpp, insitu.cpp, pnp.cpp); adding one is that file,
// an entry here, its trial function in protocol.cpp's dispatch and its tables in report.cpp
// (docs/README.md).

#include <string>
#include <vector>

namespace scooter::experiment {

enum class ProtocolId { kIsolation, kSelection, kInsitu, kPnp };

struct ProtocolInfo {
  ProtocolId id;
  const char* name;     // as `run`, the lines and sweep files spell it
  const char* section;  // the paper's: 8.1 .. 8.4
  int default_trials;   // `run` without --trials
  int default_retries;  // triggers per object (and per place) without --retries
  const char* scene;    // under scenes/, without --scene
  bool tasks;           // lines grouped in tasks (a Task SR; rates' variance over tasks)
  bool paired_modes;    // one attempt per mode, auto and manual (rates per mode)
  bool by_day;          // run in sunlight by default (--night turns it off)
};

/// Every protocol, in the paper's order.
const std::vector<ProtocolInfo>& protocolRegistry();
/// The protocol of that name, or null.
const ProtocolInfo* findProtocol(const std::string& name);
/// The protocol of that name; throws std::invalid_argument naming it and the protocols there are.
const ProtocolInfo& protocolNamed(const std::string& name);
/// "isolation (8.1), insitu (8.2), pnp (8.3), selection (8.4)".
const std::string& protocolList();

}  // namespace scooter::experiment
