#pragma once
// The one way the executor calls into a node's code (open, process, close): nothing escapes the node boundary.

#include <pushflow/runtime/validator.h>

#include <exception>
#include <string>

namespace pushflow::runtime::internal {

// Calls `call` (returning a Status) for node `node`; `verb` names the call ("open", "process", "close").
// Outputs: the call's status when ok. Otherwise an error tagged with the node, as
//   "node 'NAME' (plugin 'PLUGIN') failed to VERB: MESSAGE",
// where MESSAGE is the returned error's, or says which exception escaped (a std::exception's what(), or that it was
// of an unknown type).
template <class Call>
Status guarded_call(const ResolvedNode& node, const char* verb, Call&& call) {
  Status s;
  try {
    s = call();
  } catch (const std::exception& e) {
    s = Status::Error(std::string("exception escaped ") + verb + "(): " + e.what());
  } catch (...) {
    s = Status::Error(std::string("unknown exception escaped ") + verb + "()");
  }
  if (s.ok()) return s;
  return StatusBuilder() << "node '" << node.name << "' (plugin '" << node.plugin->name() << "') failed to " << verb
                         << ": " << s.message();
}

}  // namespace pushflow::runtime::internal
