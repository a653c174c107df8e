/* twtp_print: every field of a sample, walked through tw_fields, as
 * readable lines, one JSON object per line, or CSV columns. */
#include <inttypes.h>
#include <math.h>
#include <string.h>

#include "twtp.h"

typedef enum style { STYLE_TEXT, STYLE_JSON, STYLE_CSV } style;

/* Number of elements of f (an array's length; 1 for a scalar). */
static size_t count_of(const tw_field *f)
{
  return f->size / tw_fkind_size(f->kind);
}

static void print_double(FILE *f, double v, style s)
{
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs(s == STYLE_JSON ? "null" : isnan(v) ? "nan" : v > 0 ? "inf" : "-inf", f);
}

/* One element of kind at p. */
static void print_scalar(FILE *f, tw_fkind kind, const unsigned char *p, style s)
{
  uint32_t u32;
  uint64_t u64;
  int64_t i64;
  int32_t e;
  float fl;
  double d;
  switch (kind) {
  case TW_F_U8: fprintf(f, "%u", (unsigned)*p); break;
  case TW_F_BOOL: fputs(*(const bool *)p ? "true" : "false", f); break;
  case TW_F_KEY: case TW_F_U32: memcpy(&u32, p, 4); fprintf(f, "%" PRIu32, u32); break;
  case TW_F_ENUM: memcpy(&e, p, 4); fprintf(f, "%" PRId32, e); break;
  case TW_F_INDEX: case TW_F_U64: memcpy(&u64, p, 8); fprintf(f, "%" PRIu64, u64); break;
  case TW_F_I64: memcpy(&i64, p, 8); fprintf(f, "%" PRId64, i64); break;
  case TW_F_F32: memcpy(&fl, p, 4); print_double(f, (double)fl, s); break;
  case TW_F_F64: memcpy(&d, p, 8); print_double(f, d, s); break;
  default: break;
  }
}

/* s as a JSON string (quotes, backslashes and control characters escaped). */
static void print_json_string(FILE *f, const char *str, size_t max)
{
  fputc('"', f);
  for (size_t i = 0; i < max && str[i] != '\0'; i++) {
    unsigned char c = (unsigned char)str[i];
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

static void print_members(FILE *f, const tw_field *fields, const void *sample, style s, const char *sep);

/* The trajectory: a list of point objects (JSON) or of "{t: .., angle: ..}". */
static void print_traj(FILE *f, const dds_sequence_tiltwin_TiltPoint *seq, style s)
{
  fputc('[', f);
  for (uint32_t i = 0; i < seq->_length; i++) {
    fputs(i > 0 ? ", " : "", f);
    fputc('{', f);
    print_members(f, tw_point_fields(), &seq->_buffer[i], s, ", ");
    fputc('}', f);
  }
  fputc(']', f);
}

/* n scalars of kind at p, as a list. */
static void print_list(FILE *f, tw_fkind kind, const unsigned char *p, size_t n, style s)
{
  fputc('[', f);
  for (size_t e = 0; e < n; e++) {
    fputs(e > 0 ? ", " : "", f);
    print_scalar(f, kind, p + e * tw_fkind_size(kind), s);
  }
  fputc(']', f);
}

static void print_value(FILE *f, const tw_field *fd, const unsigned char *p, style s)
{
  size_t n = count_of(fd);
  if (fd->kind == TW_F_STR) {
    print_json_string(f, (const char *)p, fd->size);
  } else if (fd->kind == TW_F_TRAJ) {
    print_traj(f, (const dds_sequence_tiltwin_TiltPoint *)(const void *)p, s);
  } else if (fd->kind == TW_F_SEQF32) {
    const dds_sequence_float *q = (const void *)p;
    print_list(f, TW_F_F32, (const unsigned char *)q->_buffer, q->_length, s);
  } else if (n == 1) {
    print_scalar(f, fd->kind, p, s);
  } else {
    print_list(f, fd->kind, p, n, s);
  }
}

/* Every member as "name": value (JSON) or name: value (text), sep between. */
static void print_members(FILE *f, const tw_field *fields, const void *sample, style s, const char *sep)
{
  for (const tw_field *fd = fields; fd->name != NULL; fd++) {
    fputs(fd == fields ? "" : sep, f);
    fprintf(f, s == STYLE_JSON ? "\"%s\": " : "%s: ", fd->name);
    print_value(f, fd, (const unsigned char *)sample + fd->offset, s);
  }
}

void twtp_print_json_members(FILE *f, tw_topic_id id, const void *sample)
{
  print_members(f, tw_fields(id), sample, STYLE_JSON, ", ");
}

void twtp_print_sample(FILE *f, tw_topic_id id, const void *sample, bool json)
{
  if (json) {
    fputc('{', f);
    twtp_print_json_members(f, id, sample);
    fputs("}\n", f);
  } else {
    print_members(f, tw_fields(id), sample, STYLE_TEXT, "\n");
    fputs("\n---\n", f);
  }
}

/* A sequence member: one CSV column, its length. */
static bool is_seq(tw_fkind kind)
{
  return kind == TW_F_TRAJ || kind == TW_F_SEQF32;
}

void twtp_print_csv_header(FILE *f, tw_topic_id id)
{
  for (const tw_field *fd = tw_fields(id); fd->name != NULL; fd++) {
    size_t n = fd->kind == TW_F_STR || is_seq(fd->kind) ? 1 : count_of(fd);
    for (size_t e = 0; e < n; e++) {
      fputs(fd == tw_fields(id) && e == 0 ? "" : ",", f);
      if (is_seq(fd->kind))
        fprintf(f, "%s_n", fd->name);
      else if (n == 1)
        fputs(fd->name, f);
      else
        fprintf(f, "%s[%zu]", fd->name, e);
    }
  }
}

void twtp_print_csv_row(FILE *f, tw_topic_id id, const void *sample)
{
  for (const tw_field *fd = tw_fields(id); fd->name != NULL; fd++) {
    const unsigned char *p = (const unsigned char *)sample + fd->offset;
    fputs(fd == tw_fields(id) ? "" : ",", f);
    if (fd->kind == TW_F_STR) {
      /* RFC 4180: in quotes, a quote doubled. */
      fputc('"', f);
      for (size_t i = 0; i < fd->size && p[i] != '\0'; i++)
        fputs(p[i] == '"' ? "\"\"" : (char[]){(char)p[i], '\0'}, f);
      fputc('"', f);
    } else if (fd->kind == TW_F_TRAJ) {
      fprintf(f, "%" PRIu32, ((const dds_sequence_tiltwin_TiltPoint *)(const void *)p)->_length);
    } else if (fd->kind == TW_F_SEQF32) {
      fprintf(f, "%" PRIu32, ((const dds_sequence_float *)(const void *)p)->_length);
    } else {
      for (size_t e = 0; e < count_of(fd); e++) {
        fputs(e > 0 ? "," : "", f);
        print_scalar(f, fd->kind, p + e * tw_fkind_size(fd->kind), STYLE_CSV);
      }
    }
  }
}
