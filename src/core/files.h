#pragma once
/// Writing a file so that it is either whole or absent.
#include <string>

namespace gaitproof {

/// Writes `content` to `path` through a temporary file in the same folder (fsync, rename): a
/// reader sees the old file or the new one, never a part. Throws RuntimeFailure naming the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace gaitproof
