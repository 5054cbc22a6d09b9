#pragma once
/// Output helpers shared by every report writer: atomic file writes, XML/HTML escaping and
/// number formatting.
#include <string>

#include "core/files.h"  // WriteFileAtomically

namespace gaitproof {

/// Reads a whole file; InputError naming it when it cannot be read.
std::string ReadWholeFile(const std::string& path);

/// Escapes &, <, >, " and ' for XML/HTML text and attribute values.
std::string XmlEscape(const std::string& s);

/// printf-style "%.*g" with `digits` significant digits ("inf", "-inf", "nan" spelled out).
std::string FormatG(double v, int digits = 4);
/// printf-style "%.*f".
std::string FormatF(double v, int decimals);
/// A probability for people: 3 significant digits, scientific below 1e-3 ("9.98e-04").
std::string FormatProbability(double p);

}  // namespace gaitproof
