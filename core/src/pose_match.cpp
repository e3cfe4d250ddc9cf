// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/pose_match.hpp"

namespace omniprof {

const char* to_string(MatchStatus status) {
  switch (status) {
    case MatchStatus::Matched:
      return "matched";
    case MatchStatus::Unsynchronised:
      return "unsynchronised";
    case MatchStatus::NotYet:
      return "not yet";
    case MatchStatus::TooOld:
      return "too old";
  }
  return "?";
}

}  // namespace omniprof
