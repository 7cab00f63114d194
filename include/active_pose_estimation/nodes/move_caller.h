// The Move service as the estimator nodes call it: sim/move or any server of Move.srv. Each
// call waits at most a timeout for the answer (roscpp's own call would wait forever for a
// server that accepted the request and then hung); the call runs on a thread of its own, and
// while one is still unanswered no other is made.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <ros/ros.h>

#include "active_pose_estimation/core/grid.h"

namespace ape_nodes {

class MoveCaller {
 public:
  enum class Outcome {
    kMoved,    // the server moved the camera (cell: where it is now)
    kRefused,  // the server answered that it did not move (message: why; cell: where it is)
    kFailed,   // no server, a broken connection, or no answer within the timeout
  };
  struct Answer {
    Outcome outcome = Outcome::kFailed;
    ape::Cell2 cell;
    std::string message;
  };

  MoveCaller() = default;
  MoveCaller(const ros::NodeHandle& nh, std::string service, double timeout_s);

  // Requests the move and waits for the answer (at most the timeout).
  Answer call(int action);
  // Whether a server of the service is there, waiting at most wait_s for one.
  bool available(double wait_s) const;
  const std::string& service() const { return service_; }

 private:
  struct Call;  // shared between the caller and the thread that makes the call
  ros::NodeHandle nh_;
  std::string service_;
  double timeout_s_ = 10.0;
  std::shared_ptr<Call> unanswered_;  // a call that timed out and has not returned yet
};

}  // namespace ape_nodes
