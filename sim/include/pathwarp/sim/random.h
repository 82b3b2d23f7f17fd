// A small, portable pseudo-random generator for validation samples and
// feedback noise: the same seed gives the same numbers on every platform and
// standard library (std:: distributions do not promise that).
// SplitMix64 (Steele, Lea, Flood 2014) for the stream, Box-Muller for normals.
#ifndef PATHWARP_SIM_RANDOM_H_
#define PATHWARP_SIM_RANDOM_H_

#include <cmath>
#include <cstdint>

namespace pathwarp {

// SplitMix64's output function: a well-mixed 64-bit hash of x.
inline uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The seed of sample `index` of a run with base seed `seed`: independent of
// how the samples are split over threads or shards.
inline uint64_t SampleSeed(uint64_t seed, uint64_t index) { return Mix64(Mix64(seed) ^ index); }

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t Next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // in [0, 1), 53 bits
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // standard normal (Box-Muller; one value per call)
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double Normal(double mean, double sd) { return mean + sd * Normal(); }

 private:
  uint64_t state_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_RANDOM_H_
