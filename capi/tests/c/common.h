/* Shared by test.c and example.cpp: read a file, read the Rust runtime's reference values. */
#ifndef BSSRDF_TEST_COMMON_H
#define BSSRDF_TEST_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The whole file at `path` in a malloc'd buffer; *len its length. Exits on failure. */
static unsigned char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) { fprintf(stderr, "cannot open %s\n", path); exit(2); }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = (unsigned char *)malloc((size_t)n + 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) { fprintf(stderr, "cannot read %s\n", path); exit(2); }
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* `key value` lines printed by `cargo run -p bssrdf-capi --example reference`. */
#define MAX_REFS 512
static char ref_keys[MAX_REFS][96];
static double ref_values[MAX_REFS];
static int ref_count;

static void load_refs(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) { fprintf(stderr, "cannot open %s\n", path); exit(2); }
    char line[256];
    while (fgets(line, sizeof line, f) && ref_count < MAX_REFS) {
        char *space = strrchr(line, ' ');
        if (!space || (size_t)(space - line) >= sizeof ref_keys[0]) continue;
        memcpy(ref_keys[ref_count], line, (size_t)(space - line));
        ref_keys[ref_count][space - line] = 0;
        ref_values[ref_count] = strtod(space + 1, NULL);
        ref_count++;
    }
    fclose(f);
    if (ref_count == 0) { fprintf(stderr, "no reference values in %s\n", path); exit(2); }
}

/* The reference value for `key`; exits if the Rust side did not print it. */
static double ref(const char *key) {
    for (int i = 0; i < ref_count; i++)
        if (strcmp(ref_keys[i], key) == 0) return ref_values[i];
    fprintf(stderr, "no reference value %s\n", key);
    exit(2);
}

#endif
