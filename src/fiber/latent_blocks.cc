#include "fiber/latent_blocks.h"

#include <algorithm>
#include <istream>
#include <ostream>

namespace musculus::fiber
{
  LatentBlocks::LatentBlocks(const unsigned int n_nodes,
                             const std::vector<double> &stimulus_weight,
                             const bool multirate)
  {
    const unsigned int half = n_nodes / 2;
    if (n_nodes <= 2 * block_size)
      block_begin = {0, n_nodes};
    else
      {
        const unsigned int centre_begin = half - block_size / 2,
                           centre_end   = n_nodes - half + block_size / 2;
        for (unsigned int b = centre_begin; b > 0; b = b > block_size ? b - block_size : 0)
          block_begin.push_back(b);
        block_begin.push_back(0);
        std::reverse(block_begin.begin(), block_begin.end());
        for (unsigned int e = centre_end; e < n_nodes; e += block_size)
          block_begin.push_back(e);
        block_begin.push_back(n_nodes);
      }
    n = static_cast<unsigned int>(block_begin.size()) - 1;
    latent.assign(n, multirate);
    stimulated.assign(n, 0);
    for (unsigned int b = 0; b < n; ++b)
      for (unsigned int i = block_begin[b]; i < block_begin[b + 1]; ++i)
        if (stimulus_weight[i] != 0)
          stimulated[b] = 1;
    pending.assign(n, 0.0);
    span.assign(n, 0.0);
    rate.assign(n, 0.0);
  }

  bool LatentBlocks::defer(const unsigned int b,
                           const double dt,
                           const bool on_grid,
                           const double rest_time_step)
  {
    pending[b] += dt;
    return on_grid || pending[b] >= rest_time_step * (1 - 1e-6);
  }

  double LatentBlocks::take_pending(const unsigned int b)
  {
    const double time = pending[b];
    if (time <= 0)
      return 0;
    span[b] += time;
    pending[b] = 0;
    return time;
  }

  void LatentBlocks::start_step()
  {
    std::fill(span.begin(), span.end(), 0.0);
  }

  double LatentBlocks::classify(const bool multirate,
                                const double rest_threshold,
                                const double upstroke_threshold,
                                unsigned long long &latent_node_steps)
  {
    for (unsigned int b = 0; b < n; ++b)
      {
        // Next to an upstroke (a neighbour faster than the upstroke threshold) a block wakes
        // before the foot of the action potential reaches it: a latent block would let V rise
        // by diffusion for up to Rest time step without its sodium current, and the front would
        // cross the block boundary in steps (seen as double upstrokes there at Rest threshold 5).
        const bool near_upstroke = (b > 0 && rate[b - 1] > upstroke_threshold) ||
                                   (b + 1 < n && rate[b + 1] > upstroke_threshold);
        latent[b] = multirate && rate[b] < rest_threshold && !near_upstroke;
        if (latent[b])
          latent_node_steps += block_begin[b + 1] - block_begin[b];
      }
    return *std::max_element(rate.begin(), rate.end());
  }

  void LatentBlocks::save(std::ostream &out) const
  {
    out.write(reinterpret_cast<const char *>(latent.data()), n);
    out.write(reinterpret_cast<const char *>(pending.data()), n * sizeof(double));
  }

  void LatentBlocks::load(std::istream &in)
  {
    in.read(reinterpret_cast<char *>(latent.data()), n);
    in.read(reinterpret_cast<char *>(pending.data()), n * sizeof(double));
  }
} // namespace musculus::fiber
