// The network of the covariance benchmark: a convergent network of 50 images and 2000 targets on
// a 12 m reflector, self-calibrating, datum by four fixed rim points.

#include "rtcal/adjust/network.h"

#include "simulated_network.h"

namespace rtcal::bench {

adjust::Network SimulatedCovarianceNetwork() {
  rtcal::test::NetworkSpec spec;
  spec.self_calibration = true;
  spec.images = 50;
  spec.targets = 2000;
  return rtcal::test::SimulateConvergentNetwork(spec).network;
}

}  // namespace rtcal::bench
