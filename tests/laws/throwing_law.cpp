// A C++ law for the tests of the law ABI that breaks its contract: from the parameter
// `throw_at` [s] on, decide throws a C++ exception out through the C ABI instead of
// returning JAMLAB_LAW_ERROR with a message. Before that it commands 1 m/s to every vehicle.
#include <jamlab/law_plugin.h>

#include <stdexcept>

namespace {

const jamlab_law_parameter kParameters[] = {{"throw_at", 3.0, "s", "decide throws from this time on"}};

struct ThrowingLaw {
  double throw_at;
};

}  // namespace

extern "C" {

uint32_t jamlab_law_abi_version(void) { return JAMLAB_LAW_ABI_VERSION; }

const jamlab_law_parameter* jamlab_law_parameters(size_t* count) {
  *count = 1;
  return kParameters;
}

int jamlab_law_create(const jamlab_law_setup* setup, void** law, char*, size_t) {
  *law = new ThrowingLaw{setup->parameters[0]};
  return JAMLAB_LAW_OK;
}

int jamlab_law_decide(void* law, const jamlab_law_step* step, jamlab_law_decisions* decisions, char*, size_t) {
  if (step->time >= static_cast<ThrowingLaw*>(law)->throw_at) throw std::runtime_error("deliberate exception");
  for (size_t k = 0; k < step->vehicles; ++k) decisions->command[k] = 1.0;
  return JAMLAB_LAW_OK;
}

void jamlab_law_destroy(void* law) { delete static_cast<ThrowingLaw*>(law); }

}  // extern "C"
