#include "worker/video/video_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/ops/child_process.h"

namespace ribo {
namespace fs = std::filesystem;
namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string TailOf(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string tail = text.str();
  if (tail.size() > 600) tail = tail.substr(tail.size() - 600);
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  return tail;
}

std::vector<std::string> FfmpegArguments(const std::string& ffmpeg, VideoFormat format,
                                         const VideoSettings& s, const std::string& out) {
  std::vector<std::string> argv = {ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-video_size",
                                   std::to_string(s.width) + "x" + std::to_string(s.height),
                                   "-framerate",
                                   Number(s.fps),
                                   "-i",
                                   "pipe:0",
                                   "-an"};
  if (format == VideoFormat::kMp4) {
    argv.insert(argv.end(), {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                             "yuv420p", "-movflags", "+faststart", "-f", "mp4", out});
  } else {
    // One palette for the whole clip, so colours do not flicker between frames.
    argv.insert(argv.end(), {"-filter_complex",
                             "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse",
                             "-loop", "0", "-f", "gif", out});
  }
  return argv;
}

// ffmpeg reading frames from a pipe.
class Encoder {
 public:
  Status Start(const std::vector<std::string>& argv, const std::string& log) {
    int fds[2];
    // Close-on-exec: ffmpeg must not hold the write end, or it never sees the input end.
    if (pipe2(fds, O_CLOEXEC) != 0) return Failure("cannot make a pipe for ffmpeg");
    ChildSpec ffmpeg;
    ffmpeg.argv = argv;
    ffmpeg.input = fds[0];
    ffmpeg.output = log;
    Result<pid_t> pid = StartChild(ffmpeg);
    close(fds[0]);
    if (!pid) {
      close(fds[1]);
      return pid.failure();
    }
    pid_ = *pid;
    pipe_ = fds[1];
    return Status::Ok();
  }

  // False when ffmpeg stopped reading (it failed; its log says why).
  bool Write(const Image& image) const {
    const auto* data = image.rgb.data();
    std::size_t left = image.rgb.size();
    while (left > 0) {
      const ssize_t n = write(pipe_, data, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    return true;
  }

  // ffmpeg's exit status once its input is closed; -1 if it did not exit normally.
  int Finish() {
    if (pipe_ >= 0) close(pipe_);
    pipe_ = -1;
    const int status = WaitChild(pid_);
    pid_ = -1;
    return status;
  }

  ~Encoder() {
    if (pid_ > 0) (void)Finish();
  }

 private:
  pid_t pid_ = -1;
  int pipe_ = -1;
};

}  // namespace

Result<VideoFormat> VideoFormatOf(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".mp4") return VideoFormat::kMp4;
  if (extension == ".gif") return VideoFormat::kGif;
  return Error{"--video " + path + ": expected a file ending in .mp4 or .gif"};
}

Status CheckVideoSettings(const VideoSettings& s, VideoFormat format) {
  if (s.width < 16 || s.height < 16 || s.width > 3840 || s.height > 2160) {
    return Error{"--video-size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                 ": expected 16x16 to 3840x2160"};
  }
  if (format == VideoFormat::kMp4 && (s.width % 2 != 0 || s.height % 2 != 0)) {
    return Error{"--video-size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                 ": an MP4 needs an even width and height"};
  }
  if (!(s.fps >= 1 && s.fps <= 120))
    return Error{"--video-fps " + Number(s.fps) + ": expected 1 to 120"};
  if (!(s.speed >= 0.01 && s.speed <= 100))
    return Error{"--video-speed " + Number(s.speed) + ": expected 0.01 to 100"};
  if (s.supersample < 1 || s.supersample > 4) return Error{"supersampling: expected 1 to 4"};
  return Status::Ok();
}

Status ParseVideoSize(const std::string& text, VideoSettings* settings) {
  int width = 0;
  int height = 0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) != 3 || x != 'x') {
    return Error{"--video-size " + text + ": expected WIDTHxHEIGHT, for example 640x360"};
  }
  settings->width = width;
  settings->height = height;
  return Status::Ok();
}

Result<std::string> FindFfmpeg() {
  if (const char* chosen = std::getenv("RIBO_FFMPEG"); chosen && *chosen) {
    if (access(chosen, X_OK) == 0) return std::string(chosen);
    return Error{std::string("RIBO_FFMPEG=") + chosen + ": not an executable file"};
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return Error{
      "ffmpeg is not installed, and videos need it: apt-get install ffmpeg "
      "(deploy/local/setup.sh installs it)"};
}

Status WriteVideoFile(const ::ribo::v1::Trajectory& trajectory, const std::string& path,
                      const VideoSettings& settings,
                      const std::function<void(std::size_t, std::size_t)>& progress) {
  Result<VideoFormat> format = VideoFormatOf(path);
  if (!format) return format.failure();
  if (auto checked = CheckVideoSettings(settings, *format); !checked) return checked;
  Result<std::string> ffmpeg = FindFfmpeg();
  if (!ffmpeg) return ffmpeg.failure();
  const std::string partial = path + ".partial";
  const std::string log = path + ".log";
  // A dead ffmpeg must fail the write, not end this process.
  std::signal(SIGPIPE, SIG_IGN);
  Encoder encoder;
  if (auto started = encoder.Start(FfmpegArguments(*ffmpeg, *format, settings, partial), log);
      !started) {
    return started;
  }
  bool fed = true;
  Status rendered = RenderVideo(
      trajectory, settings,
      [&](const Image& frame) -> Status {
        fed = encoder.Write(frame);
        return fed ? Status::Ok() : Status(Failure("ffmpeg stopped reading frames"));
      },
      progress);
  const int exit_code = encoder.Finish();
  std::error_code ignored;
  if (!rendered.ok() && fed) {
    fs::remove(partial, ignored);
    return rendered;
  }
  if (exit_code != 0) {
    fs::remove(partial, ignored);
    if (exit_code == 127) return Error{*ffmpeg + ": cannot run it (see " + log + ")"};
    return Failure("ffmpeg failed on " + path + " (its log: " + log + "): " + TailOf(log));
  }
  std::error_code error;
  fs::rename(partial, path, error);
  if (error) return Failure(path + ": " + error.message());
  fs::remove(log, ignored);
  return Status::Ok();
}

}  // namespace ribo
