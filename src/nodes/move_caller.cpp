#include "active_pose_estimation/nodes/move_caller.h"

#include <chrono>
#include <cstdio>
#include <condition_variable>
#include <thread>

#include "active_pose_estimation/Move.h"

namespace ape_nodes {

struct MoveCaller::Call {
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  Answer answer;
};

MoveCaller::MoveCaller(const ros::NodeHandle& nh, std::string service, double timeout_s)
    : nh_(nh), service_(std::move(service)), timeout_s_(timeout_s) {}

bool MoveCaller::available(double wait_s) const {
  const std::string name = nh_.resolveName(service_);
  return ros::service::waitForService(name, ros::Duration(wait_s));
}

MoveCaller::Answer MoveCaller::call(int action) {
  if (unanswered_) {
    std::lock_guard<std::mutex> lock(unanswered_->mutex);
    if (!unanswered_->done) {
      Answer a;
      a.message = "the previous call to " + service_ + " is still unanswered";
      return a;
    }
  }
  auto call = std::make_shared<Call>();
  ros::NodeHandle nh = nh_;
  const std::string service = service_;
  std::thread([call, nh, service, action]() mutable {
    Answer a;
    active_pose_estimation::Move srv;
    srv.request.direction = static_cast<uint8_t>(action);
    ros::ServiceClient client = nh.serviceClient<active_pose_estimation::Move>(service);
    if (!client.call(srv)) {
      a.message = "the call to " + client.getService() + " failed (no server?)";
    } else {
      a.outcome = srv.response.success ? Outcome::kMoved : Outcome::kRefused;
      a.cell = ape::Cell2{srv.response.cell_x, srv.response.cell_y};
      a.message = srv.response.message;
    }
    std::lock_guard<std::mutex> lock(call->mutex);
    call->answer = a;
    call->done = true;
    call->done_cv.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(call->mutex);
  if (!call->done_cv.wait_for(lock, std::chrono::duration<double>(timeout_s_),
                              [&] { return call->done; })) {
    unanswered_ = call;
    Answer a;
    char within[32];
    std::snprintf(within, sizeof within, "%.1f s", timeout_s_);
    a.message = service_ + " did not answer within " + within;
    return a;
  }
  unanswered_.reset();
  return call->answer;
}

}  // namespace ape_nodes
