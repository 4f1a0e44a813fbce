/* fuzz_log.h: the fuzz targets' error counter (a log callback): how many
 * errors were logged and the last one's code. */
#ifndef GLINT_FUZZ_LOG_H
#define GLINT_FUZZ_LOG_H
#include "glint.h"

typedef struct fuzz_log {
    int errors;
    glint_result code;
} fuzz_log;

static inline void fuzz_log_count(void *user, glint_log_level level, glint_result code,
                                  const char *message)
{
    fuzz_log *l = user;
    (void)message; /* formatted all the same: the messages are fuzzed too */
    if (level == GLINT_LOG_LEVEL_ERROR) {
        l->errors++;
        l->code = code;
    }
}

#endif
