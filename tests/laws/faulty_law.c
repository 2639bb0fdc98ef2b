/* A law in plain C that breaks the process it runs in, for the tests of how a run that dies
 * says so (tests/test_crash.cpp): from the time its parameter names on, decide dereferences
 * a null pointer (segfault_at), calls abort() (abort_at), calls exit(3) (exit_at), never
 * returns (hang_at), or allocates and touches grow_mb MB at every step, up to grow_cap_mb
 * in all (grow_from). Each says what it does on stderr first, as a law's own last words.
 * Before that it commands `speed` to every vehicle. */
#include <jamlab/law_plugin.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { SPEED, SEGFAULT_AT, ABORT_AT, EXIT_AT, HANG_AT, GROW_FROM, GROW_MB, GROW_CAP_MB, PARAMETER_COUNT };

static const jamlab_law_parameter parameters[PARAMETER_COUNT] = {
    {"speed", 1.0, "m/s", "command to every vehicle"},
    {"segfault_at", INFINITY, "s", "dereference a null pointer from this time on"},
    {"abort_at", INFINITY, "s", "call abort() from this time on"},
    {"exit_at", INFINITY, "s", "call exit(3) from this time on"},
    {"hang_at", INFINITY, "s", "never return from decide from this time on"},
    {"grow_from", INFINITY, "s", "allocate and touch grow_mb MB per step from this time on"},
    {"grow_mb", 16.0, "MB", "allocated per step"},
    {"grow_cap_mb", 1024.0, "MB", "allocated in all at most"},
};

typedef struct faulty_law {
  double value[PARAMETER_COUNT];
  double grown_mb;
  void* grown; /* the last block allocated, each holding the one before: kept, so never elided */
} faulty_law;

uint32_t jamlab_law_abi_version(void) { return JAMLAB_LAW_ABI_VERSION; }

const jamlab_law_parameter* jamlab_law_parameters(size_t* count) {
  *count = PARAMETER_COUNT;
  return parameters;
}

int jamlab_law_create(const jamlab_law_setup* setup, void** law, char* message, size_t message_size) {
  faulty_law* made = calloc(1, sizeof *made);
  if (!made) {
    snprintf(message, message_size, "out of memory");
    return JAMLAB_LAW_ERROR;
  }
  memcpy(made->value, setup->parameters, sizeof made->value);
  *law = made;
  return JAMLAB_LAW_OK;
}

/* What the law does to its process at time t, said on stderr first. */
static void breakAt(faulty_law* self, double t) {
  if (t >= self->value[SEGFAULT_AT]) {
    fprintf(stderr, "faulty_law: dereferencing a null pointer at t = %g s\n", t);
    volatile int* nowhere = NULL;
    *nowhere = 1;
  }
  if (t >= self->value[ABORT_AT]) {
    fprintf(stderr, "faulty_law: calling abort() at t = %g s\n", t);
    abort();
  }
  if (t >= self->value[EXIT_AT]) {
    fprintf(stderr, "faulty_law: calling exit(3) at t = %g s\n", t);
    exit(3);
  }
  if (t >= self->value[HANG_AT]) {
    fprintf(stderr, "faulty_law: hanging at t = %g s\n", t);
    for (;;) pause();
  }
  if (t >= self->value[GROW_FROM] && self->grown_mb + self->value[GROW_MB] <= self->value[GROW_CAP_MB]) {
    const size_t bytes = (size_t)(self->value[GROW_MB] * 1024.0 * 1024.0);
    void** block = malloc(bytes);
    if (block) {
      memset(block, 1, bytes); /* resident, not only reserved; never freed */
      block[0] = self->grown;
      self->grown = block;
      self->grown_mb += self->value[GROW_MB];
    }
  }
}

int jamlab_law_decide(void* law, const jamlab_law_step* step, jamlab_law_decisions* decisions, char* message,
                      size_t message_size) {
  (void)message;
  (void)message_size;
  faulty_law* self = law;
  breakAt(self, step->time);
  for (size_t k = 0; k < step->vehicles; ++k) decisions->command[k] = self->value[SPEED];
  return JAMLAB_LAW_OK;
}

void jamlab_law_destroy(void* law) { free(law); }
