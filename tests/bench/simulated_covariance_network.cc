// The network of the covariance benchmark: compiled into rtcal_adjust_bench only when the
// simulator tests/adjust/simulated_network.h exists (see CMakeLists.txt).

#include "rtcal/adjust/network.h"

#include "simulated_network.h"

namespace rtcal::bench {

adjust::Network SimulatedCovarianceNetwork() {
  // TODO(integration): field names of NetworkSpec and SimulatedNetwork as the simulator defines
  // them; the benchmark wants a convergent network of 50 images and 2000 targets.
  rtcal::test::NetworkSpec spec;
  spec.images = 50;
  spec.targets = 2000;
  return rtcal::test::SimulateConvergentNetwork(spec).network;
}

}  // namespace rtcal::bench
