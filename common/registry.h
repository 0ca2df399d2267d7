// The one name-to-factory registry, used by controllers (controller/registry.h), engines
// (bridge/engine.h), scenarios (bridge/scenario.h) and the learn2drive commands. Each
// implementation registers itself from its own .cpp file through a static Registrar, so adding
// one is a one-file change; lists in help texts come from names() and summary().
//
// Each kind defines one instance in a .cpp file of the library that owns it (a function-local
// static behind an instance() function), so there is one table per process even across shared
// libraries.
#pragma once

#include "error.h"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace l2d {

/// Factory: what an entry makes (usually a std::function); UnknownNameError: thrown for an unknown name.
template <class Factory, class UnknownNameError = InputError>
class Registry {
public:
    struct Entry {
        std::string summary;
        Factory factory;
    };

    /// `kind` names an entry in messages ("controller"); `prefix` starts them ("--engine: ").
    explicit Registry(std::string kind, std::string prefix = "") : kind_(std::move(kind)), prefix_(std::move(prefix)) {}

    /// Throws InternalError for a name registered already: two implementations under one name is
    /// a programming error (a plugin's "idm" silently replaced the built-in one), not an override.
    void add(const std::string& name, std::string summary, Factory factory) {
        if (!entries_.emplace(name, Entry{std::move(summary), std::move(factory)}).second)
            throw InternalError(kind_ + " '" + name + "' is registered twice (pick another name)");
    }
    bool contains(const std::string& name) const { return entries_.count(name) != 0; }
    /// The entry of `name`; throws UnknownNameError("<prefix>unknown <kind> 'x' (known: a b c)").
    const Entry& at(const std::string& name) const {
        auto it = entries_.find(name);
        if (it == entries_.end()) {
            std::string msg = prefix_ + "unknown " + kind_ + " '" + name + "' (known:";
            for (const auto& [known, entry] : entries_) msg += " " + known;
            throw UnknownNameError(msg + ")");
        }
        return it->second;
    }
    /// Calls the factory of `name` with `args`. A factory that makes a pointer must make one:
    /// InternalError "<kind> 'x': its factory returned nothing" for a null one (a break-it review:
    /// a user's registered controller whose factory returned an empty unique_ptr made l2d::run
    /// segfault on both engines).
    template <class... Args>
    auto create(const std::string& name, Args&&... args) const {
        auto made = at(name).factory(std::forward<Args>(args)...);
        if constexpr (requires { made == nullptr; })
            if (made == nullptr) throw InternalError(kind_ + " '" + name + "': its factory returned nothing (a null pointer)");
        return made;
    }
    /// Registered names, sorted.
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& [name, entry] : entries_) out.push_back(name);
        return out;
    }
    /// The summary of `name`, or "".
    std::string summary(const std::string& name) const {
        auto it = entries_.find(name);
        return it == entries_.end() ? std::string() : it->second.summary;
    }
    const std::map<std::string, Entry>& entries() const { return entries_; }

private:
    std::string kind_, prefix_;
    std::map<std::string, Entry> entries_;
};

}  // namespace l2d
