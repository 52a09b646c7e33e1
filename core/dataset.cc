#include "core/dataset.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

std::optional<std::size_t> Dataset::Index(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

const std::vector<double>* Dataset::Find(std::string_view name) const {
  auto i = Index(name);
  return i ? &columns_[*i] : nullptr;
}

const std::vector<double>& Dataset::Get(std::string_view name) const {
  auto i = Index(name);
  if (!i) throw InputError(fmt::format("dataset '{}': column '{}' is missing", meta.name, name));
  return columns_[*i];
}

void Dataset::AddColumn(std::string name, std::vector<double> values) {
  if (Has(name)) throw InputError(fmt::format("dataset '{}': column '{}' added twice", meta.name, name));
  if (!columns_.empty() && values.size() != rows())
    throw InputError(fmt::format("dataset '{}': column '{}' has {} rows, expected {}", meta.name, name, values.size(), rows()));
  index_.emplace(name, names_.size());
  names_.push_back(std::move(name));
  columns_.push_back(std::move(values));
}

std::size_t Dataset::AddEmptyColumn(std::string name) {
  if (Has(name)) throw InputError(fmt::format("dataset '{}': column '{}' added twice", meta.name, name));
  index_.emplace(name, names_.size());
  names_.push_back(std::move(name));
  columns_.emplace_back();
  return columns_.size() - 1;
}

void Dataset::AppendRows(const Dataset& other, double time_offset_s) {
  if (names_.empty()) {
    names_ = other.names_;
    index_ = other.index_;
    columns_.assign(names_.size(), {});
  }
  if (other.names_ != names_) throw InputError("cannot append datasets with different columns");
  for (std::size_t c = 0; c < names_.size(); ++c) {
    const bool is_time = names_[c] == "t";
    auto& dst = columns_[c];
    for (double v : other.columns_[c]) dst.push_back(is_time ? v + time_offset_s : v);
  }
}

std::string StemOf(const std::string& path) {
  for (std::string_view ext : {".csv", ".json"}) {
    if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
      return path.substr(0, path.size() - ext.size());
  }
  return path;
}

}  // namespace mubench
