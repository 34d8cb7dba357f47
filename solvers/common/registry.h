// A name -> plug-in table for one kind of plug-in (laws, integrators, synthesis backends, ...).
// Built-ins are added by an explicit call per layer, never by a static initialiser: the libraries
// are static archives, and the linker drops an object file nothing references, so a plug-in that
// registered itself from there would vanish silently. Each layer's accessor (e.g. Laws()) makes
// its registry on first use and calls its RegisterBuiltins then; users add their own with Add.
//
// Entry is a plain struct with at least `std::string name` and `std::string summary` (one line
// for `concord --list`), plus whatever the kind needs: a factory, capabilities, an option schema.
// Add may run concurrently with lookups; entries are never removed, so references stay valid.
#pragma once

#include <deque>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/common/names.h"

namespace concord {

template <class Entry>
class Registry {
 public:
  // kind: what an entry is, for messages ("law", "integrator").
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  const std::string& kind() const { return kind_; }

  // InternalError for an empty or a taken name: two plug-ins never share one.
  const Entry& Add(Entry entry) {
    std::unique_lock lock(mutex_);
    CONCORD_THROW_UNLESS(!entry.name.empty(), kind_ + " plug-in without a name");
    for (const auto& e : entries_)
      CONCORD_THROW_UNLESS(e.name != entry.name, kind_ + " '" + entry.name + "' is registered twice");
    entries_.push_back(std::move(entry));
    return entries_.back();
  }

  // nullptr when no entry has that name.
  const Entry* Find(std::string_view name) const {
    std::shared_lock lock(mutex_);
    for (const auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  // The entry called name; InputError(source, field, "unknown <kind> 'x': ...") otherwise, so an
  // unknown name can never fall through to another plug-in.
  const Entry& Get(std::string_view name, const std::string& source = "",
                   const std::string& field = "") const {
    if (const Entry* e = Find(name)) return *e;
    throw InputError(source, field, "unknown " + kind_ + " " + NotOneOf(std::string(name), Names()));
  }

  std::vector<std::string> Names() const {
    std::shared_lock lock(mutex_);
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }

  // Every entry, in registration order (a copy: safe while others register).
  std::vector<Entry> Entries() const {
    std::shared_lock lock(mutex_);
    return {entries_.begin(), entries_.end()};
  }

 private:
  std::string kind_;
  mutable std::shared_mutex mutex_;
  std::deque<Entry> entries_;
};

}  // namespace concord
