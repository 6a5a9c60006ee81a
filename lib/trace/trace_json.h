// Trace files: the JSON form of a Trace (header, polygons, events, ray trees), written by
// `shadelab trace`, read back by the viewer and `shadelab diff`. The schema is documented in
// docs/trace-format.md. Reading is strict: a malformed file throws InputError "file: what".
#pragma once

#include <string>

#include "trace/trace.h"

namespace shadelab {

// The JSON text of `trace` (numbers with round-trip precision; non-finite numbers as the
// strings "inf", "-inf", "nan").
std::string TraceToJson(const Trace& trace);
// Writes TraceToJson(trace) to `path` atomically.
void WriteTraceJson(const Trace& trace, const std::string& path);

// Parses a trace; `path_for_errors` names the file in messages.
Trace ParseTraceJson(const std::string& text, const std::string& path_for_errors);
Trace ReadTraceJson(const std::string& path);

}  // namespace shadelab
