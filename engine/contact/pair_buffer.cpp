#include "contact/pair_buffer.hpp"

namespace dem {

std::size_t PairForceBuffer::bytes() const {
  std::size_t s = posOf.capacity() * sizeof(int32_t) + plan.bytes();
  for (const auto& a : arenas) s += a.data.bytes();
  for (const auto& v : ownTorque) s += v.bytes();
  for (const auto& v : historyIn) s += v.capacity() * sizeof(double);
  for (const auto& v : touching) s += v.capacity() * sizeof(int32_t);
  return s;
}

void resizePairBuffer(PairForceBuffer& b, std::size_t pairs) {
  b.posOf.assign(pairs, 0);
  b.contacts = 0;
  b.plan.planThreads = 0;  // the plan follows the list
  b.evaluated = false;
}

}  // namespace dem
