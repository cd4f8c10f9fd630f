#include <chrono>
#include <cstdio>
#include <thread>
int main(){auto a=__builtin_ia32_rdtsc();auto t=std::chrono::steady_clock::now();std::this_thread::sleep_for(std::chrono::milliseconds(500));auto b=__builtin_ia32_rdtsc();double s=std::chrono::duration<double>(std::chrono::steady_clock::now()-t).count();std::printf("TSC %.3f GHz\n",(b-a)/s/1e9);}
