"""Build backend/starcal/astro/data/star_names.csv, StarCal's names table.

Proper names, Bayer and Flamsteed designations come from the OS bright-star catalog
(CC0; tests/data/os-bright-star-catalog). Chinese names (中国星名) of the bright
stars field crews use are StarCal's own list below. Run from the repository root:

    python scripts/make_star_names.py tests/data/os-bright-star-catalog/os-bright-star-catalog-hip.utf8
"""

import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "backend"))
from starcal.astro.catalog import read_os_bsc  # noqa: E402

CHINESE = {
    11767: "勾陈一", 32349: "天狼星", 30438: "老人星", 69673: "大角", 91262: "织女一",
    24608: "五车二", 24436: "参宿七", 37279: "南河三", 7588: "水委一", 27989: "参宿四",
    68702: "马腹一", 97649: "河鼓二", 60718: "十字架二", 21421: "毕宿五", 80763: "心宿二",
    65474: "角宿一", 37826: "北河三", 113368: "北落师门", 102098: "天津四", 62434: "十字架三",
    49669: "轩辕十四", 33579: "弧矢七", 36850: "北河二", 85927: "尾宿八", 61084: "十字架一",
    25336: "参宿五", 25428: "五车五", 45238: "南船五", 26311: "参宿二", 109268: "鹤一",
    26727: "参宿一", 62956: "玉衡", 54061: "天枢", 15863: "天船三", 34444: "弧矢一",
    90185: "箕宿三", 67301: "摇光", 86228: "尾宿五", 41037: "海石一", 28360: "五车三",
    82273: "三角形三", 31681: "井宿三", 100751: "孔雀十一", 30324: "军市一", 46390: "星宿一",
    9884: "娄宿三", 72607: "北极二", 3419: "土司空", 92855: "斗宿四", 68933: "库楼三",
    677: "壁宿二", 5447: "奎宿九", 86032: "候", 14576: "大陵五", 57632: "五帝座一",
    53910: "天璇", 58001: "天玑", 59774: "天权", 65378: "开阳", 3179: "王良四", 746: "王良一",
    87833: "天棓四", 105199: "天钩五", 113963: "室宿一", 113881: "室宿二", 1067: "壁宿一",
    107315: "危宿三", 77070: "天市右垣七", 74785: "氐宿四", 72622: "氐宿一", 63608: "太微左垣四",
    61941: "太微左垣二", 63125: "常陈一", 76267: "贯索四", 95947: "辇道增七", 100453: "天津一",
    68756: "右枢", 72105: "梗河一", 67927: "右摄提一", 84012: "宋", 2081: "火鸟六",
    9640: "天大将军一", 14135: "天囷一", 27366: "参宿六", 25930: "参宿三", 35904: "弧矢二",
    44816: "天记", 39429: "弧矢增二十二", 78401: "房宿三", 78820: "房宿四", 84345: "帝座",
    80816: "河中", 97278: "河鼓三", 17702: "昴宿六", 71683: "南门二", 6686: "阁道三",
    4427: "策", 116727: "少卫增八", 75097: "北极一", 85822: "勾陈二", 82080: "勾陈三",
    50583: "轩辕十二", 54872: "西上相", 59803: "轸宿一", 61359: "轸宿四", 8903: "娄宿一",
    30343: "井宿一", 35550: "天樽二", 93506: "斗宿六", 89931: "箕宿二", 90496: "斗宿二",
    85696: "尾宿九", 109074: "危宿一", 106278: "虚宿一",
}

# IAU-WGSN proper names for stars of the list above that the OS-BSC leaves unnamed.
PROPER = {
    4427: "Navi", 9640: "Almach", 30343: "Tejat", 35550: "Wasat", 39429: "Naos",
    50583: "Algieba", 61359: "Kraz", 63125: "Cor Caroli", 72622: "Zubenelgenubi",
    75097: "Pherkad", 78820: "Acrab", 82080: "Urodelus", 84012: "Sabik", 84345: "Rasalgethi",
    85696: "Lesath", 85822: "Yildun", 95947: "Albireo", 106278: "Sadalsuud",
    109074: "Sadalmelik", 116727: "Errai",
}


def main(source: str) -> None:
    _, names = read_os_bsc(Path(source).read_text(encoding="utf-8"))
    by_hip = {n["hip"]: n for n in names}
    missing = sorted(set(CHINESE) - set(by_hip))
    if missing:
        raise SystemExit(f"Chinese names for stars not in the OS-BSC: {missing}")
    out = Path(__file__).resolve().parents[1] / "backend/starcal/astro/data/star_names.csv"
    with out.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["hip", "proper_name", "bayer", "flamsteed", "constellation", "chinese_name"])
        for hip in sorted(by_hip):
            n = by_hip[hip]
            proper = n["proper_name"] or PROPER.get(hip, "")
            w.writerow([hip, proper, n["bayer"], n["flamsteed"], n["constellation"], CHINESE.get(hip, "")])
    print(f"wrote {len(by_hip)} names ({len(CHINESE)} Chinese) to {out}")


if __name__ == "__main__":
    main(sys.argv[1])
