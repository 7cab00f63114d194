// The rostest nodes' private parameters (the <param>s of their .test files).
#pragma once

#include <string>

#include <ros/ros.h>

namespace ape_test {

/// The test node's private parameter `name`, or `fallback` when the .test does not set it.
template <class T>
T param(const std::string& name, T fallback) {
  T v = fallback;
  ros::NodeHandle("~").param(name, v, fallback);
  return v;
}

}  // namespace ape_test
