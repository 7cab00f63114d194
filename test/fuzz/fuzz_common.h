// Shared helpers of the libFuzzer targets (test/fuzz/, cmake/fuzz.cmake, scripts/test_sanitizers.sh).
//
// Each target feeds the fuzz bytes to one loader or conversion and accepts only the errors its
// contract names (ConfigError for the YAML loaders, std::invalid_argument for the message
// checks, ...). Any other exception escapes, std::terminate aborts and libFuzzer reports the
// input as a crash, like an ASan or UBSan report would.
#pragma once

#include <ros/serialization.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"

// ASan's and UBSan's defaults for every target, also when a fuzzer is run by hand.
extern "C" const char* __asan_default_options() { return "detect_leaks=1"; }
extern "C" const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1";
}

namespace ape_fuzz {

inline const std::string& sourceDir() {
  static const std::string dir = [] {
    const char* env = std::getenv("APE_SOURCE_DIR");
    return std::string(env && *env ? env : APE_SOURCE_DIR);
  }();
  return dir;
}

// The shipped object library and configuration, loaded once.
inline const ape::ObjectLibrary& library() {
  static const ape::ObjectLibrary lib =
      ape::ObjectLibrary::loadFile(sourceDir() + "/config/objects.yaml");
  return lib;
}
inline const ape::Configuration& configuration() {
  static const ape::Configuration config =
      ape::loadConfigurationFile(sourceDir() + "/config/ape.yaml");
  return config;
}

// An allocator that refuses (std::bad_alloc) any allocation above kMaxMessageBytes.
constexpr size_t kMaxMessageBytes = 64u << 20;
template <class T>
struct BoundedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = BoundedAllocator<U>;
  };
  BoundedAllocator() = default;
  template <class U>
  BoundedAllocator(const BoundedAllocator<U>&) {}
  T* allocate(size_t n) {
    if (n > kMaxMessageBytes / sizeof(T)) throw std::bad_alloc();
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, size_t n) { std::allocator<T>().deallocate(p, n); }
  template <class U>
  bool operator==(const BoundedAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const BoundedAllocator<U>&) const { return false; }
};

// Deserialises a ROS message (template Msg, e.g. sensor_msgs::Image_) from the bytes as a
// subscriber does; false for the messages roscpp itself rejects: too short, or a length
// prefix it would allocate gigabytes for. roscpp sizes a vector from the 4-byte length on
// the wire before it reads the data; on a node a huge one ends in std::bad_alloc, which roscpp
// catches (the message is dropped), but ASan reports the allocation as out of memory. So the
// bytes are read first into the message with BoundedAllocator (at most kMaxMessageBytes per
// array), then, when that succeeded, into the real message: the same lengths, all bounded.
template <template <class> class Msg>
bool deserialize(const uint8_t* data, size_t size, Msg<std::allocator<void>>* msg) {
  namespace ser = ros::serialization;
  try {
    Msg<BoundedAllocator<void>> bounded;
    ser::IStream probe(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
    ser::deserialize(probe, bounded);
  } catch (const ser::StreamOverrunException&) {
    return false;
  } catch (const std::bad_alloc&) {
    return false;
  } catch (const std::length_error&) {
    return false;
  }
  ser::IStream stream(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
  ser::deserialize(stream, *msg);
  return true;
}

// Aborts (a finding) when a property of an accepted result does not hold.
#define APE_FUZZ_CHECK(cond)                                                         \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                  \
    }                                                                                \
  } while (0)

}  // namespace ape_fuzz
