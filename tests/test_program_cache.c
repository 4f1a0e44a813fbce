/* test_program_cache.c: the binary cache of built kernel programs
 * (host/program_cache.c). A second context loads what the first kept and
 * renders the same bytes without compiling; a damaged or foreign file is
 * a miss (the program is compiled and the file replaced), never an error
 * or another image; GLINT_CACHE_DIR=off writes nothing. Each test gets a
 * cache directory of its own. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "util.h"

typedef struct cache_log {
    int from_cache, built;
} cache_log;

static void count(void *user, glint_log_level level, glint_result code, const char *msg)
{
    cache_log *c = user;
    if (level == GLINT_LOG_LEVEL_INFO && strstr(msg, "kernel program built in"))
        ++*(strstr(msg, "from the binary cache") ? &c->from_cache : &c->built);
}

/* A fresh context renders a small lit scene; *log counts its program builds
 * by where they came from. Returns the RGB8 bytes (free them). */
static uint8_t *render_once(cache_log *log)
{
    memset(log, 0, sizeof *log);
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    d.log = count;
    d.log_user = log;
    d.log_level = GLINT_LOG_LEVEL_INFO;
    d.device = getenv("GLINT_DEVICE");
    glint_context *ctx;
    assert_int_equal(glint_context_create(&d, &ctx), GLINT_OK);
    glint_scene *s;
    assert_int_equal(glint_scene_create(ctx, &s), GLINT_OK);
    uint32_t mat = test_flat_material(s);
    test_add_front_light(s);
    const double xy[] = {4, 4, 60, 8, 10, 56};
    test_ortho_pixels(s, 64, 64);
    test_add_screen_tris(s, 64, 64, xy, 1, 0, mat, NULL);
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), 64, 64};
    assert_int_equal(glint_frame_create(ctx, &fd, &f), GLINT_OK);
    assert_int_equal(glint_render(ctx, s, NULL, f), GLINT_OK);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    uint8_t *out = malloc(64 * 64 * 3);
    assert_non_null(out);
    memcpy(out, im.data, 64 * 64 * 3);
    glint_frame_destroy(f);
    glint_scene_destroy(s);
    glint_context_destroy(ctx);
    return out;
}

/* The cache files in dir (names into names[], up to 8). */
static int list(const char *dir, char names[][512])
{
    int n = 0;
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strstr(e->d_name, ".bin") && n < 8)
            snprintf(names[n++], 512, "%s/%s", dir, e->d_name);
    closedir(d);
    return n;
}

static void fresh_dir(char *dir, size_t n)
{
    snprintf(dir, n, "%s/glint-cache-test-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    assert_non_null(mkdtemp(dir));
    setenv("GLINT_CACHE_DIR", dir, 1);
}

static void remove_dir(const char *dir)
{
    char names[8][512];
    for (int i = 0, n = list(dir, names); i < n; ++i)
        remove(names[i]);
    rmdir(dir);
}

/* A fresh context renders want's bytes again, building `built` programs
 * from source and loading `from_cache` from the cache. */
static void renders_again(const uint8_t *want, int built, int from_cache)
{
    cache_log log;
    uint8_t *got = render_once(&log);
    assert_int_equal(log.built, built);
    assert_int_equal(log.from_cache, from_cache);
    assert_memory_equal(want, got, 64 * 64 * 3);
    free(got);
}

/* Writes n bytes as the whole of path. */
static void rewrite(const char *path, const uint8_t *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static void test_second_process_loads(void **state)
{
    (void)state;
    char dir[256], names[8][512];
    fresh_dir(dir, sizeof dir);
    cache_log a;
    uint8_t *first = render_once(&a);
    assert_int_equal(a.from_cache, 0);
    assert_true(a.built >= 2); /* vertex and raster */
    assert_int_equal(list(dir, names), a.built); /* one file each */
    renders_again(first, 0, a.built);
    free(first);
    remove_dir(dir);
}

static void test_damaged_files_are_misses(void **state)
{
    (void)state;
    char dir[256], names[8][512];
    fresh_dir(dir, sizeof dir);
    cache_log a;
    uint8_t *want = render_once(&a);
    int n = list(dir, names);
    assert_true(n >= 2);
    /* the first: cut in half; the second: its key changed (its first line,
     * glint's version, as another glint would have it) */
    size_t size;
    uint8_t *bytes = test_read_file(names[0], &size);
    rewrite(names[0], bytes, size / 2);
    free(bytes);
    bytes = test_read_file(names[1], &size);
    char *key = strstr((char *)bytes, "\n") + 1; /* past the magic line */
    key[0] ^= 1;
    rewrite(names[1], bytes, size);
    free(bytes);
    renders_again(want, 2, a.built - 2); /* both compiled again */
    renders_again(want, 0, a.built);     /* and both files replaced */
    free(want);
    remove_dir(dir);
}

static void test_off_writes_nothing(void **state)
{
    (void)state;
    char dir[256], names[8][512];
    fresh_dir(dir, sizeof dir);
    setenv("GLINT_CACHE_DIR", "off", 1);
    cache_log a;
    free(render_once(&a));
    assert_int_equal(a.from_cache, 0);
    assert_int_equal(list(dir, names), 0);
    remove_dir(dir);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_second_process_loads),
        cmocka_unit_test(test_damaged_files_are_misses),
        cmocka_unit_test(test_off_writes_nothing),
    };
    return test_main(argc, argv, "program cache", tests, NULL, NULL);
}
