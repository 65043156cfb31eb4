#pragma once
// Writing a file so that a reader, or a run killed mid-write, sees the old
// file or the new one, never half of one: the content goes to PATH.tmp,
// is flushed, and is renamed over PATH (rename is atomic within a file
// system, POSIX).
#include <functional>
#include <iosfwd>
#include <string>

namespace granlift::io {

// Writes `text` to `path` atomically. Throws std::runtime_error naming the
// file and the reason if it cannot.
void write_file_atomically(const std::string& path, const std::string& text);

// The same with a writer callback (large or binary files): `write` fills the
// stream; the file replaces `path` only if every write succeeded. Throws
// std::runtime_error naming the file and the reason otherwise (the
// temporary is removed).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// As above, but reports failure by returning false instead of throwing.
bool try_write_file_atomically(const std::string& path,
                               const std::function<void(std::ostream&)>& write) noexcept;

}  // namespace granlift::io
