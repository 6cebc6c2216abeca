#include "spacemesh/viewer/refinement.h"

namespace spacemesh::viewer {

std::optional<RefinementRequest> Refinement::next(bool moving) {
  if (in_flight_) return std::nullopt;
  if (requested_version_ != version_) {
    in_flight_ = RefinementRequest{version_, false};
  } else if (!moving && !requested_full_) {
    in_flight_ = RefinementRequest{version_, true};
  } else {
    return std::nullopt;
  }
  requested_version_ = version_;
  requested_full_ = in_flight_->full;
  return in_flight_;
}

void Refinement::delivered(const RefinementRequest& request, bool shown) {
  in_flight_.reset();
  if (shown) shown_ = request;
}

bool Refinement::refined() const {
  return !in_flight_ && shown_ && shown_->version == version_ && shown_->full;
}

}  // namespace spacemesh::viewer
