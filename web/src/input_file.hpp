#pragma once
// The input files of `cmasim view DIR`: each one must be a regular file of at most a given size.
// A link is never followed and a FIFO never blocks: the problem says what the file is instead.
#include <cstdint>
#include <memory>
#include <string>

#include "byte_reader.hpp"

namespace cmasim::web {

// What is at `path` when it is not a regular file: "missing", "is a symbolic link", "is a FIFO
// (named pipe)", "is a directory", ...; "" for a regular file (links are not followed).
std::string what_is_there(const std::string& path);

// Opens `path` for reading (O_NOFOLLOW | O_NONBLOCK, checked again with fstat after opening).
// On a problem, returns null and sets `problem` ("PATH: error: is a FIFO (named pipe)", "PATH:
// error: is 9000000000 bytes, more than the 8589934592 allowed for it", ...).
// `bound` says where the bound comes from, in that message.
std::unique_ptr<ByteReader> open_input(const std::string& path, std::uint64_t max_bytes,
                                       std::string& problem,
                                       const std::string& bound = "docs/replay.md");

}  // namespace cmasim::web
