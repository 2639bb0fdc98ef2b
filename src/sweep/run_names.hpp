#pragma once
// A sweep run's directory name, from its axes' keys and values: `robots=12_control=acc2`.
// Safe as one path component (letters, digits, '.', '-', '=' and '_' between axes; never
// "..") and readable: a path in a value is its file's stem (`control=plugin-cth` for
// plugin:../laws/cth.so), a fleet's key keeps the fleet's name (`av.control=acc1`, apart
// from a top-level `control=acc1`). Where the short form would give two runs one name, the
// longer one is used; where even that does, the sweep is bad input.

#include <string>
#include <vector>

namespace jamlab::sweep {

// `values[a]` lists axis a's values as TOML text (quotes included); the result holds the
// name part of each value of each axis, "key=value", in the same order.
std::vector<std::vector<std::string>> runNameParts(const std::vector<std::string>& axes,
                                                   const std::vector<std::vector<std::string>>& values);

}  // namespace jamlab::sweep
