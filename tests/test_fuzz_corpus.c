/* test_fuzz_corpus.c: the regression driver of the fuzz targets
 * (tests/fuzz/fuzz_gltf.c and fuzz_exr.c, linked in), in zstd's way: every
 * input of the committed corpora (tests/fuzz/corpus, minimized by make
 * fuzz-merge; tests/fuzz/exr_corpus, by make fuzz-exr-merge) and every past
 * crasher (tests/fuzz/crashers) goes through its target without libFuzzer,
 * so make test (under the sanitizers too) keeps them fixed. A target aborts
 * on a broken contract; the sanitizers catch the rest.
 * GLINT_FUZZ_INPUT=FILE_OR_DIR replays something else through the glTF
 * target (GLINT_FUZZ_EXR_INPUT, GLINT_FUZZ_API_INPUT through the others): a
 * fresh crash. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int glint_fuzz_exr_one(const uint8_t *data, size_t size); /* fuzz_exr.c, renamed */
int glint_fuzz_api_one(const uint8_t *data, size_t size); /* fuzz_api.c, renamed */

typedef int (*fuzz_target)(const uint8_t *data, size_t size);

/* Runs target on path, or on every regular file in it; returns how many
 * inputs ran. */
static int replay_with(fuzz_target target, const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return 0;
    if (S_ISREG(st.st_mode)) {
        size_t n;
        uint8_t *data = test_read_file(path, &n);
        target(data, n);
        free(data);
        return 1;
    }
    DIR *d = opendir(path);
    if (!d)
        fail_msg("cannot open %s", path);
    int count = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        char sub[4096];
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        if (stat(sub, &st) == 0 && S_ISREG(st.st_mode))
            count += replay_with(target, sub);
    }
    closedir(d);
    return count;
}

static int replay(const char *path)
{
    return replay_with(LLVMFuzzerTestOneInput, path);
}

static void test_replay_corpus(void **state)
{
    (void)state;
    const char *input = getenv("GLINT_FUZZ_INPUT");
    if (input && *input) {
        int n = replay(input);
        printf("  %d inputs from %s\n", n, input);
        assert_true(n > 0);
        return;
    }
    int corpus = replay("tests/fuzz/corpus"), crashers = replay("tests/fuzz/crashers");
    printf("  %d corpus inputs, %d past crashers\n", corpus, crashers);
    assert_true(corpus > 50);
    assert_true(crashers >= 1);
}

/* The EXR reader's corpus: glint's own files (half, float, odd sizes) and
 * hostile ones (data windows at the int32 limits and past the pixel limit,
 * duplicate and unknown channels, chunk tables out of the file, truncated
 * files); the target aborts on a broken contract. */
static void test_replay_exr_corpus(void **state)
{
    (void)state;
    const char *input = getenv("GLINT_FUZZ_EXR_INPUT");
    if (input && *input) {
        int n = replay_with(glint_fuzz_exr_one, input);
        printf("  %d inputs from %s\n", n, input);
        assert_true(n > 0);
        return;
    }
    int corpus = replay_with(glint_fuzz_exr_one, "tests/fuzz/exr_corpus");
    printf("  %d EXR corpus inputs\n", corpus);
    assert_true(corpus >= 20);
}

/* The API's corpus: programs of calls with hostile values (NaN, inf,
 * denormals, huge counts, NULL pointers), rendered on the device. */
static void test_replay_api_corpus(void **state)
{
    (void)state;
    const char *input = getenv("GLINT_FUZZ_API_INPUT");
    const int n = replay_with(glint_fuzz_api_one, input && *input ? input : "tests/fuzz/api_corpus");
    printf("  %d API programs\n", n);
    assert_true(n >= (input && *input ? 1 : 10));
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_replay_corpus),
        cmocka_unit_test(test_replay_exr_corpus),
        cmocka_unit_test(test_replay_api_corpus),
    };
    return test_main(argc, argv, "fuzz corpus", tests, NULL, NULL);
}
