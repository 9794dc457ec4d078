// The ASan build's one suppression (asan_fastdds_statistics_delete.cpp) hides Fast DDS's
// mismatched delete and nothing else:
//   adcs_asan_suppression_test endpoints  creates and deletes Fast DDS readers and writers (and
//                                         their participant) through adcs_dds: no ASan report;
//   adcs_asan_suppression_test mismatch   deletes an object through a pointer to its base with
//                                         a non-virtual destructor, in this project's code:
//                                         ASan still reports new-delete-type-mismatch.
#include <cstdio>
#include <cstring>
#include <memory>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"

namespace {

// The same deallocated size as the suppressed Fast DDS delete (56 bytes): only the frame tells
// them apart.
struct Base {
  char bytes[56]{};
};
static_assert(sizeof(Base) == 56);
struct Derived : Base {
  char more[40]{};
};

// Not inlined: the mismatched delete must come from a frame of this project.
__attribute__((noinline)) void DeleteThroughBase(Base* b) {
  delete b;  // NOLINT: the deliberate error
}

void Endpoints() {
  adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(""));
  adcs::dds::ParticipantOptions options;
  options.domain_id = 160;  // apart from the tests' domains (61..69, 100..140)
  options.name = "asan_suppression_test";
  adcs::dds::Participant participant(options);
  for (int i = 0; i < 3; ++i) {
    adcs::dds::Reader<adcs::msg::LoopTimingPubSubType> reader(
        participant, adcs::idl::kLoopTimingTopic, "timing_reader",
        [](const auto&, const auto&, std::int64_t) {});
    adcs::dds::Writer<adcs::msg::LoopTimingPubSubType> writer(
        participant, adcs::idl::kLoopTimingTopic, "timing_writer");
  }
}

int Mismatch() {
  Base* const b = new Derived();
  DeleteThroughBase(b);
  std::puts("no report: the suppression hides more than Fast DDS's delete");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "endpoints") == 0) {
    Endpoints();  // the participant too
    std::puts("endpoints created and deleted");
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "mismatch") == 0) return Mismatch();
  std::fprintf(stderr, "usage: %s endpoints|mismatch\n", argv[0]);
  return 2;
}
