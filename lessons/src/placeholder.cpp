// Placeholder so the lessons library has a source until lessons/src lands (issue 6).
namespace shadelab::lessons {
int kLessonsPlaceholder = 0;
}
