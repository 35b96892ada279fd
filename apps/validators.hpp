#pragma once
/// \file validators.hpp
/// CLI11 validators that also refuse what CLI::Range lets through: NaN, infinities and text after
/// the number, with messages of the form `--option VALUE: what is allowed` (CLI11 prefixes the
/// option name).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace vfit::app {

/// A finite number in [lo, hi].
CLI::Validator in_range(double lo, double hi);
/// A finite number in (lo, hi]: above lo, at most hi.
CLI::Validator above(double lo, double hi = 1e300);
/// A finite number in [lo, hi] given in thousandths (mm, mm/s), stored divided by 1000 (m, m/s):
/// the range is checked on the number as typed.
CLI::Validator thousandths(double lo, double hi);
/// A shard K/N: integers 0 ≤ K < N, nothing else in the text.
CLI::Validator shard_spec();

/// Throws InputError naming `option` when writing `output` (or its sidecar) would overwrite one of
/// `inputs` (or theirs): paths compared after resolving links and `..`. Empty inputs are skipped.
void refuse_overwrite(const std::string& option, const std::string& output, const std::vector<std::string>& inputs);
/// The same against every file directly inside `folder` (a dataset an output must not clobber).
void refuse_overwrite_in(const std::string& option, const std::string& output, const std::string& folder);

}  // namespace vfit::app
