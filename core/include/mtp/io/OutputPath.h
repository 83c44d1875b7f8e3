#pragma once
// Rules for the files the program writes (run files, CSV, reports): an output never lands on
// something unexpected, and a reader never sees it half written (written under a temporary name in
// the same folder, then renamed in one step).

#include <filesystem>

#include "mtp/base/Result.h"

namespace mtp {

/// May `path` be created (or, with `overwrite`, replaced) as an output file? Refused: a directory,
/// a symbolic link that points nowhere, anything that is not a regular file (FIFO, device, socket),
/// and an existing file unless `overwrite`. Errors IoErrc::OutputExists (message: add --overwrite) and
/// IoErrc::OutputRefused; the message names the path.
Status checkOutputPath(const std::filesystem::path& path, bool overwrite);

/// Renames `from` to `to` in one step (same file system). Replaces an existing `to` only with
/// `overwrite`; otherwise fails with IoErrc::OutputExists when `to` appeared in the meantime
/// (renameat2 RENAME_NOREPLACE, or link + unlink where the file system lacks it). The folder is
/// synced so the new name survives a power loss. Error IoErrc::OutputWrite names `to` and the cause.
Status publishFile(const std::filesystem::path& from, const std::filesystem::path& to, bool overwrite);

/// A fresh, unused temporary name next to `path` (same folder, hidden): ".NAME.tmp-XXXXXX".
std::filesystem::path temporarySibling(const std::filesystem::path& path);

/// True when `a` and `b` both exist and are the same file (hard links and symbolic links included).
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace mtp
