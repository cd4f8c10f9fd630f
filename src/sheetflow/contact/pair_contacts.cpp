// The compiled instances of the ball-pair contact loop for the engine's contact laws, built with the flags
// that let the compiler vectorize the law over a batch of contacts (CMakeLists.txt): sqrt need not set errno,
// and a division or sqrt may run in a lane whose result is then discarded. Neither changes a computed value.
// Kept to this file so that no other loop is vectorized by them: a loop over bodies split between threads
// would then round its parts' edges differently for each thread count.
#include "sheetflow/contact/contact_forces.hpp"

namespace sheetflow::detail {

template void accumulate_pairs<false, LinearSpringDashpot>(World&, NeighbourList&, const LinearSpringDashpot&,
                                                          const ContactOptions&, double, std::size_t, std::size_t,
                                                          Vec3*, Vec3*, ContactStats&);
template void accumulate_pairs<true, LinearSpringDashpot>(World&, NeighbourList&, const LinearSpringDashpot&,
                                                         const ContactOptions&, double, std::size_t, std::size_t,
                                                         Vec3*, Vec3*, ContactStats&);
template void accumulate_pairs<false, HertzMindlin>(World&, NeighbourList&, const HertzMindlin&, const ContactOptions&,
                                                   double, std::size_t, std::size_t, Vec3*, Vec3*, ContactStats&);

}  // namespace sheetflow::detail
