/* fuzz_log.h: the fuzz targets' error counter (a log callback): how many
 * errors were logged and the last one's code; and the bare context of the
 * targets that need no device. */
#ifndef GLINT_FUZZ_LOG_H
#define GLINT_FUZZ_LOG_H
#include <string.h>

#include "../../host/context.h"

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

/* A context without a device (only its log set, every message formatted):
 * enough for loading and reading, which touch no OpenCL. */
static inline void fuzz_bare_context(glint_context *ctx, fuzz_log *log)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->host.log = fuzz_log_count;
    ctx->host.log_user = log;
    ctx->host.log_level = GLINT_LOG_LEVEL_DEBUG;
}

#endif
